<scene version="3.0.0">
	<!-- An anisotropic brushed-aluminium plate (GGX, alpha_u != alpha_v; the brushing follows
	     dp/du of the rectangle's uvs, i.e. its local x axis) in an open diffuse corner, lit by two
	     directional lights. Written for manylight's tests; see ATTRIBUTION.md. -->
	<default name="spp" value="64" />
	<default name="resx" value="128" />
	<default name="resy" value="128" />
	<default name="max_depth" value="65" />
	<integrator type="path">
		<integer name="max_depth" value="$max_depth" />
	</integrator>
	<sensor type="perspective">
		<float name="fov" value="45" />
		<transform name="to_world">
			<lookat origin="0, 3.2, 4.2" target="0, 0.2, 0" up="0, 1, 0" />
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

	<bsdf type="roughconductor" id="brushed">
		<string name="material" value="Al" />
		<string name="distribution" value="ggx" />
		<float name="alpha_u" value="0.04" />
		<float name="alpha_v" value="0.35" />
	</bsdf>
	<bsdf type="twosided" id="wall">
		<bsdf type="diffuse">
			<rgb name="reflectance" value="0.7, 0.68, 0.62" />
		</bsdf>
	</bsdf>
	<bsdf type="twosided" id="red">
		<bsdf type="diffuse">
			<rgb name="reflectance" value="0.65, 0.12, 0.08" />
		</bsdf>
	</bsdf>
	<bsdf type="twosided" id="blue">
		<bsdf type="diffuse">
			<rgb name="reflectance" value="0.1, 0.2, 0.6" />
		</bsdf>
	</bsdf>

	<!-- Brushed metal floor plate, rotated 30 degrees about the vertical so the brushing is oblique. -->
	<shape type="rectangle">
		<transform name="to_world">
			<rotate x="1" angle="-90" />
			<scale x="1.6" y="1" z="1.6" />
			<rotate y="1" angle="30" />
		</transform>
		<ref id="brushed" />
	</shape>
	<!-- Back wall and left wall (open at the front, right and top). -->
	<shape type="rectangle">
		<transform name="to_world">
			<scale x="2.4" y="1" z="1" />
			<translate x="0" y="1" z="-2.2" />
		</transform>
		<ref id="wall" />
	</shape>
	<shape type="rectangle">
		<transform name="to_world">
			<rotate y="1" angle="90" />
			<scale x="1" y="1" z="2.2" />
			<translate x="-2.4" y="1" z="0" />
		</transform>
		<ref id="red" />
	</shape>
	<!-- Two diffuse blocks standing on the plate. -->
	<shape type="cube">
		<transform name="to_world">
			<scale x="0.3" y="0.45" z="0.3" />
			<rotate y="1" angle="20" />
			<translate x="-0.7" y="0.45" z="-0.8" />
		</transform>
		<ref id="wall" />
	</shape>
	<shape type="cube">
		<transform name="to_world">
			<scale x="0.25" y="0.25" z="0.25" />
			<rotate y="1" angle="-35" />
			<translate x="0.8" y="0.25" z="0.3" />
		</transform>
		<ref id="blue" />
	</shape>

	<!-- A warm key light from the upper right behind the plate, a cool fill from the left front. -->
	<emitter type="directional">
		<vector name="direction" value="-0.35, -0.8, 0.5" />
		<rgb name="irradiance" value="3.0, 2.7, 2.3" />
	</emitter>
	<!-- A dim sky all round, so that no silhouette lies against black. -->
	<emitter type="constant">
		<rgb name="radiance" value="0.04, 0.05, 0.07" />
	</emitter>
	<emitter type="directional">
		<vector name="direction" value="0.6, -0.55, -0.3" />
		<rgb name="irradiance" value="0.5, 0.6, 0.8" />
	</emitter>
</scene>
