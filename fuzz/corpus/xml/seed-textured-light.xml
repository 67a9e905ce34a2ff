<scene version="3.0.0">
	<!-- Textured parameters that Mitsuba 3 allows beyond colours: an area light whose radiance
	     is a bitmap texture, reflected in a rough aluminium floor whose GGX roughness is a
	     checkerboard texture (alpha 0.03 / 0.3), with a rough-glass panel whose roughness is
	     textured as well. Written for manylight's tests; see ATTRIBUTION.md. -->
	<default name="spp" value="64" />
	<default name="resx" value="96" />
	<default name="resy" value="96" />
	<default name="max_depth" value="12" />
	<integrator type="path">
		<integer name="max_depth" value="$max_depth" />
	</integrator>
	<sensor type="perspective">
		<float name="fov" value="55" />
		<transform name="to_world">
			<lookat origin="0, 1.4, 3.2" target="0, 0.7, 0" up="0, 1, 0" />
		</transform>
		<sampler type="independent">
			<integer name="sample_count" value="$spp" />
		</sampler>
		<film type="hdrfilm">
			<integer name="width" value="$resx" />
			<integer name="height" value="$resy" />
			<rfilter type="box" />
		</film>
	</sensor>

	<bsdf type="twosided" id="white">
		<bsdf type="diffuse">
			<rgb name="reflectance" value="0.7, 0.7, 0.7" />
		</bsdf>
	</bsdf>

	<!-- Floor: 4 x 4, rough aluminium with a checkerboard of roughness in uv. -->
	<shape type="rectangle">
		<transform name="to_world">
			<rotate x="1" angle="-90" />
			<scale x="2" y="1" z="2" />
		</transform>
		<bsdf type="roughconductor">
			<string name="material" value="Al" />
			<string name="distribution" value="ggx" />
			<texture type="checkerboard" name="alpha">
				<rgb name="color0" value="0.03" />
				<rgb name="color1" value="0.3" />
				<transform name="to_uv">
					<scale x="4" y="4" />
				</transform>
			</texture>
		</bsdf>
	</shape>
	<!-- Back wall, diffuse. -->
	<shape type="rectangle">
		<transform name="to_world">
			<scale x="2" y="1.5" z="1" />
			<translate x="0" y="1.5" z="-2" />
		</transform>
		<ref id="white" />
	</shape>
	<!-- The light: a 1.6 x 0.8 panel in the back, facing the camera and the floor, its radiance
	     an 8 x 4 linear EXR (bilinear lookups): bright cells going from warm to cool, each
	     between dim ones. -->
	<shape type="rectangle">
		<transform name="to_world">
			<scale x="0.8" y="0.4" z="1" />
			<rotate x="1" angle="30" />
			<translate x="0" y="1.6" z="-1.4" />
		</transform>
		<bsdf type="diffuse">
			<rgb name="reflectance" value="0" />
		</bsdf>
		<emitter type="area">
			<texture type="bitmap" name="radiance">
				<string name="filename" value="radiance.exr" />
			</texture>
		</emitter>
	</shape>
	<!-- A rough glass panel standing on the floor, GGX roughness textured in uv. -->
	<shape type="rectangle">
		<transform name="to_world">
			<scale x="0.45" y="0.45" z="1" />
			<rotate y="1" angle="-35" />
			<translate x="-0.8" y="0.45" z="0" />
		</transform>
		<bsdf type="roughdielectric">
			<string name="distribution" value="ggx" />
			<float name="int_ior" value="1.5" />
			<texture type="checkerboard" name="alpha">
				<rgb name="color0" value="0.02" />
				<rgb name="color1" value="0.4" />
				<transform name="to_uv">
					<scale x="3" y="3" />
				</transform>
			</texture>
		</bsdf>
	</shape>
	<!-- A weak constant fill light so that no region is black. -->
	<emitter type="constant">
		<rgb name="radiance" value="0.05" />
	</emitter>
</scene>
