<scene version="3.0.0">
	<!-- An isometric (orthographic) view of blocks and a sphere on a checkerboard floor, lit by
	     a rectangular area light and a dim sky; parallel edges stay parallel and size does not
	     shrink with distance. The view extent comes from to_world's scale (the film spans
	     [-1, 1] in camera x before it); a Lanczos filter (3 lobes, negative lobes).
	     Written for manylight's tests; see ATTRIBUTION.md. -->
	<default name="spp" value="64" />
	<default name="resx" value="128" />
	<default name="resy" value="96" />
	<default name="max_depth" value="4" />
	<integrator type="path">
		<integer name="max_depth" value="$max_depth" />
	</integrator>
	<sensor type="orthographic">
		<float name="near_clip" value="0.1" />
		<float name="far_clip" value="100" />
		<transform name="to_world">
			<scale x="2.6" y="2.6" z="1" />
			<lookat origin="6, 5, 6" target="0, 0.4, 0" up="0, 1, 0" />
		</transform>
		<sampler type="independent">
			<integer name="sample_count" value="$spp" />
		</sampler>
		<film type="hdrfilm">
			<integer name="width" value="$resx" />
			<integer name="height" value="$resy" />
			<rfilter type="lanczos" />
		</film>
	</sensor>

	<shape type="rectangle">
		<transform name="to_world">
			<rotate x="1" angle="-90" />
			<scale x="3" y="1" z="3" />
		</transform>
		<bsdf type="diffuse">
			<texture type="checkerboard" name="reflectance">
				<rgb name="color0" value="0.75, 0.75, 0.7" />
				<rgb name="color1" value="0.2, 0.22, 0.25" />
				<transform name="to_uv">
					<scale x="6" y="6" />
				</transform>
			</texture>
		</bsdf>
	</shape>
	<shape type="cube">
		<transform name="to_world">
			<scale x="0.5" y="0.5" z="0.5" />
			<translate x="-1" y="0.5" z="-0.8" />
		</transform>
		<bsdf type="diffuse">
			<rgb name="reflectance" value="0.7, 0.3, 0.1" />
		</bsdf>
	</shape>
	<shape type="cube">
		<transform name="to_world">
			<scale x="0.35" y="0.8" z="0.35" />
			<rotate y="1" angle="30" />
			<translate x="1.1" y="0.8" z="-1" />
		</transform>
		<bsdf type="diffuse">
			<rgb name="reflectance" value="0.2, 0.45, 0.7" />
		</bsdf>
	</shape>
	<shape type="sphere">
		<point name="center" x="0.3" y="0.45" z="1.1" />
		<float name="radius" value="0.45" />
		<bsdf type="diffuse">
			<rgb name="reflectance" value="0.6, 0.6, 0.2" />
		</bsdf>
	</shape>

	<!-- A 1.6 x 1.6 area light 4 above the floor, facing down. -->
	<shape type="rectangle">
		<transform name="to_world">
			<scale x="0.8" y="0.8" z="1" />
			<rotate x="1" angle="90" />
			<translate x="-0.5" y="4" z="0.5" />
		</transform>
		<emitter type="area">
			<rgb name="radiance" value="9, 8.5, 7.5" />
		</emitter>
	</shape>
	<emitter type="constant">
		<rgb name="radiance" value="0.12, 0.13, 0.16" />
	</emitter>
</scene>
