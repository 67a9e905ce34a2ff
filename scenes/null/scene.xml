<scene version="3.0.0">
	<!-- Mitsuba 3's `null` BSDF: an invisible sphere (null) around a diffuse one, and an
	     invisible panel between the area light and the floor. Light crosses null surfaces
	     unchanged on camera rays and on scattered paths; shadow rays towards the light are
	     blocked by them in both renderers, so the light arrives by BSDF sampling through them
	     and each crossing counts as a bounce (max_depth). Written for manylight's tests; see
	     ATTRIBUTION.md. -->
	<default name="spp" value="64" />
	<default name="resx" value="96" />
	<default name="resy" value="72" />
	<default name="max_depth" value="10" />
	<integrator type="path">
		<integer name="max_depth" value="$max_depth" />
	</integrator>
	<sensor type="perspective">
		<float name="fov" value="45" />
		<transform name="to_world">
			<lookat origin="0, 2.5, 5.5" target="0, 0.6, 0" up="0, 1, 0" />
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

	<shape type="rectangle">
		<transform name="to_world">
			<rotate x="1" angle="-90" />
			<scale value="4" />
		</transform>
		<bsdf type="diffuse">
			<rgb name="reflectance" value="0.6, 0.55, 0.5" />
		</bsdf>
	</shape>
	<shape type="sphere">
		<point name="center" x="-0.6" y="0.5" z="0" />
		<float name="radius" value="0.5" />
		<bsdf type="diffuse">
			<rgb name="reflectance" value="0.2, 0.5, 0.3" />
		</bsdf>
	</shape>
	<shape type="sphere">
		<point name="center" x="-0.6" y="0.5" z="0" />
		<float name="radius" value="0.9" />
		<bsdf type="null" />
	</shape>
	<shape type="cube">
		<transform name="to_world">
			<scale value="0.4" />
			<translate x="0.9" y="0.4" z="0.2" />
		</transform>
		<bsdf type="diffuse">
			<rgb name="reflectance" value="0.7, 0.6, 0.2" />
		</bsdf>
	</shape>
	<!-- An invisible panel halfway between the light and the floor. -->
	<shape type="rectangle">
		<transform name="to_world">
			<rotate x="1" angle="90" />
			<scale x="1.2" y="1" z="1.2" />
			<translate y="1.7" z="0.2" />
		</transform>
		<bsdf type="null" />
	</shape>
	<shape type="rectangle">
		<transform name="to_world">
			<rotate x="1" angle="90" />
			<scale x="1" y="1" z="0.8" />
			<translate y="3" z="0.2" />
		</transform>
		<emitter type="area">
			<rgb name="radiance" value="7, 7, 6" />
		</emitter>
	</shape>
	<!-- A back wall, so that no part of the view sees only the uniform sky (whose pixels have no
	     variance to compare by). -->
	<shape type="rectangle">
		<transform name="to_world">
			<scale x="5" y="3" />
			<translate y="2" z="-2.0" />
		</transform>
		<bsdf type="diffuse">
			<rgb name="reflectance" value="0.5, 0.5, 0.55" />
		</bsdf>
	</shape>
	<emitter type="constant">
		<rgb name="radiance" value="0.12, 0.12, 0.15" />
	</emitter>
</scene>
