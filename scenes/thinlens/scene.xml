<scene version="3.0.0">
	<!-- Depth of field: three diffuse spheres at 3.5, 6 and 10 units from a thin-lens camera
	     focused at 6 (the middle sphere is sharp), on a checkerboard floor whose squares blur
	     with distance from the plane of focus; a Mitchell-Netravali filter (negative lobes).
	     Written for manylight's tests; see ATTRIBUTION.md. -->
	<default name="spp" value="64" />
	<default name="resx" value="128" />
	<default name="resy" value="96" />
	<default name="max_depth" value="4" />
	<integrator type="path">
		<integer name="max_depth" value="$max_depth" />
	</integrator>
	<sensor type="thinlens">
		<float name="fov" value="40" />
		<float name="aperture_radius" value="0.25" />
		<float name="focus_distance" value="6" />
		<transform name="to_world">
			<lookat origin="0, 1.0, 6" target="0, 0.55, 0" up="0, 1, 0" />
		</transform>
		<sampler type="independent">
			<integer name="sample_count" value="$spp" />
		</sampler>
		<film type="hdrfilm">
			<integer name="width" value="$resx" />
			<integer name="height" value="$resy" />
			<rfilter type="mitchell" />
		</film>
	</sensor>

	<!-- Floor: 12 x 24, a fine checkerboard of two diffuse greys. -->
	<shape type="rectangle">
		<transform name="to_world">
			<rotate x="1" angle="-90" />
			<scale x="6" y="1" z="12" />
			<translate x="0" y="0" z="-4" />
		</transform>
		<bsdf type="diffuse">
			<texture type="checkerboard" name="reflectance">
				<rgb name="color0" value="0.8, 0.78, 0.72" />
				<rgb name="color1" value="0.08, 0.08, 0.1" />
				<transform name="to_uv">
					<scale x="12" y="24" />
				</transform>
			</texture>
		</bsdf>
	</shape>
	<!-- Near (red), in focus (green), far (blue). -->
	<shape type="sphere">
		<point name="center" x="-0.9" y="0.5" z="2.5" />
		<float name="radius" value="0.5" />
		<bsdf type="diffuse">
			<rgb name="reflectance" value="0.7, 0.12, 0.08" />
		</bsdf>
	</shape>
	<shape type="sphere">
		<point name="center" x="0.2" y="0.55" z="0" />
		<float name="radius" value="0.55" />
		<bsdf type="diffuse">
			<rgb name="reflectance" value="0.15, 0.6, 0.15" />
		</bsdf>
	</shape>
	<shape type="sphere">
		<point name="center" x="1.6" y="0.7" z="-4" />
		<float name="radius" value="0.7" />
		<bsdf type="diffuse">
			<rgb name="reflectance" value="0.1, 0.2, 0.65" />
		</bsdf>
	</shape>

	<!-- A warm sun from the upper left and a cool sky. -->
	<emitter type="directional">
		<vector name="direction" value="0.5, -0.8, -0.35" />
		<rgb name="irradiance" value="2.6, 2.4, 2.1" />
	</emitter>
	<emitter type="constant">
		<rgb name="radiance" value="0.25, 0.3, 0.4" />
	</emitter>
</scene>
