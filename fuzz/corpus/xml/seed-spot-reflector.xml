<scene version="3.0.0">
	<!-- A diffuse room lit mainly by a spot light aimed at a tilted rough-copper reflector
	     (Beckmann, alpha 0.3), which throws the light onto the ceiling and walls.
	     Written for manylight's tests; see ATTRIBUTION.md. -->
	<default name="spp" value="64" />
	<default name="resx" value="128" />
	<default name="resy" value="128" />
	<default name="max_depth" value="65" />
	<integrator type="path">
		<integer name="max_depth" value="$max_depth" />
	</integrator>
	<sensor type="perspective">
		<float name="fov" value="65" />
		<transform name="to_world">
			<lookat origin="0, 1.3, 1.9" target="0, 1.1, -2" up="0, 1, 0" />
		</transform>
		<sampler type="independent">
			<integer name="sample_count" value="$spp" />
		</sampler>
		<film type="hdrfilm">
			<integer name="width" value="$resx" />
			<integer name="height" value="$resy" />
			<rfilter type="tent" />
		</film>
	</sensor>

	<bsdf type="roughconductor" id="reflector">
		<string name="material" value="Cu" />
		<string name="distribution" value="beckmann" />
		<float name="alpha" value="0.3" />
	</bsdf>
	<bsdf type="twosided" id="white">
		<bsdf type="diffuse">
			<rgb name="reflectance" value="0.75, 0.75, 0.72" />
		</bsdf>
	</bsdf>
	<bsdf type="twosided" id="green">
		<bsdf type="diffuse">
			<rgb name="reflectance" value="0.15, 0.45, 0.15" />
		</bsdf>
	</bsdf>

	<!-- Room: 4 wide, 2.6 high, 4 deep, open towards the camera. -->
	<shape type="rectangle">
		<transform name="to_world">
			<rotate x="1" angle="-90" />
			<scale x="2" y="1" z="2" />
		</transform>
		<ref id="white" />
	</shape>
	<shape type="rectangle">
		<transform name="to_world">
			<rotate x="1" angle="90" />
			<scale x="2" y="1" z="2" />
			<translate x="0" y="2.6" z="0" />
		</transform>
		<ref id="white" />
	</shape>
	<shape type="rectangle">
		<transform name="to_world">
			<scale x="2" y="1.3" z="1" />
			<translate x="0" y="1.3" z="-2" />
		</transform>
		<ref id="white" />
	</shape>
	<shape type="rectangle">
		<transform name="to_world">
			<rotate y="1" angle="90" />
			<scale x="1" y="1.3" z="2" />
			<translate x="-2" y="1.3" z="0" />
		</transform>
		<ref id="green" />
	</shape>
	<shape type="rectangle">
		<transform name="to_world">
			<rotate y="1" angle="-90" />
			<scale x="1" y="1.3" z="2" />
			<translate x="2" y="1.3" z="0" />
		</transform>
		<ref id="white" />
	</shape>
	<!-- The reflector: a 1.2 x 0.9 copper panel on the floor, nearly flat, tilted towards the back wall. -->
	<shape type="rectangle">
		<transform name="to_world">
			<scale x="0.6" y="0.45" z="1" />
			<rotate x="1" angle="-100" />
			<translate x="0.6" y="0.2" z="-0.9" />
		</transform>
		<ref id="reflector" />
	</shape>
	<!-- A diffuse block that casts a shadow of the reflected light. -->
	<shape type="cube">
		<transform name="to_world">
			<scale x="0.3" y="0.5" z="0.3" />
			<rotate y="1" angle="25" />
			<translate x="-0.9" y="0.5" z="-0.6" />
		</transform>
		<ref id="white" />
	</shape>

	<!-- The spot, high in the front left corner, aimed at the reflector. -->
	<emitter type="spot">
		<transform name="to_world">
			<lookat origin="-1.4, 2.4, 1.2" target="0.6, 0.2, -0.9" up="0, 1, 0" />
		</transform>
		<rgb name="intensity" value="160, 144, 120" />
		<float name="cutoff_angle" value="9" />
		<float name="beam_width" value="6" />
	</emitter>
</scene>
