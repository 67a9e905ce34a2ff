<scene version="3.0.0">
	<!-- Mitsuba 3 instancing: one `shapegroup` (a cube mesh, a sphere, a cylinder, each with its
	     own BSDF and transform) placed three times by `instance`s with translations, rotations
	     and uniform scales, and a second group (cube, cylinder) stretched unevenly,
	     on a diffuse floor under a rectangular area light. Written for manylight's tests; see ATTRIBUTION.md. -->
	<default name="spp" value="64" />
	<default name="resx" value="96" />
	<default name="resy" value="72" />
	<default name="max_depth" value="8" />
	<integrator type="path">
		<integer name="max_depth" value="$max_depth" />
	</integrator>
	<sensor type="perspective">
		<float name="fov" value="45" />
		<transform name="to_world">
			<lookat origin="0, 3.5, 6.5" target="0, 0.5, 0" up="0, 1, 0" />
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

	<shape type="shapegroup" id="still-life">
		<shape type="cube">
			<transform name="to_world">
				<scale value="0.3" />
				<rotate y="1" angle="20" />
				<translate x="-0.4" y="0.3" />
			</transform>
			<bsdf type="diffuse">
				<rgb name="reflectance" value="0.7, 0.3, 0.2" />
			</bsdf>
		</shape>
		<shape type="sphere">
			<point name="center" x="0.35" y="0.3" z="0.1" />
			<float name="radius" value="0.3" />
			<bsdf type="roughplastic">
				<rgb name="diffuse_reflectance" value="0.2, 0.4, 0.7" />
				<float name="alpha" value="0.15" />
			</bsdf>
		</shape>
		<shape type="cylinder">
			<point name="p0" x="0" y="0" z="-0.5" />
			<point name="p1" x="0" y="0.9" z="-0.5" />
			<float name="radius" value="0.12" />
			<bsdf type="roughconductor">
				<string name="material" value="Au" />
				<float name="alpha" value="0.1" />
			</bsdf>
		</shape>
	</shape>

	<shape type="instance">
		<ref id="still-life" />
	</shape>
	<shape type="instance">
		<ref id="still-life" />
		<transform name="to_world">
			<rotate y="1" angle="-60" />
			<scale value="0.8" />
			<translate x="-1.8" z="0.4" />
		</transform>
	</shape>
	<shape type="instance">
		<ref id="still-life" />
		<transform name="to_world">
			<rotate x="0.6" y="0.8" angle="12" />
			<rotate y="1" angle="140" />
			<scale value="1.1" />
			<translate x="1.7" y="0.02" z="0.3" />
		</transform>
	</shape>

	<!-- A second group stretched unevenly: the cube becomes a slab, the cylinder an elliptic
	     post (Mitsuba transforms the group's surfaces whole). -->
	<shape type="shapegroup" id="posts">
		<shape type="cube">
			<transform name="to_world">
				<scale value="0.2" />
				<translate y="0.2" />
			</transform>
			<bsdf type="diffuse">
				<rgb name="reflectance" value="0.3, 0.6, 0.3" />
			</bsdf>
		</shape>
		<shape type="cylinder">
			<point name="p0" x="0.45" y="0" z="0" />
			<point name="p1" x="0.45" y="0.8" z="0" />
			<float name="radius" value="0.15" />
			<bsdf type="diffuse">
				<rgb name="reflectance" value="0.8, 0.75, 0.6" />
			</bsdf>
		</shape>
	</shape>
	<shape type="instance" id="stretched">
		<ref id="posts" />
		<transform name="to_world">
			<scale x="2.2" y="0.7" z="0.8" />
			<rotate y="1" angle="30" />
			<translate x="0.2" z="1.4" />
		</transform>
	</shape>

	<shape type="rectangle">
		<transform name="to_world">
			<rotate x="1" angle="-90" />
			<scale value="4" />
		</transform>
		<bsdf type="diffuse">
			<rgb name="reflectance" value="0.55, 0.55, 0.5" />
		</bsdf>
	</shape>
	<shape type="rectangle">
		<transform name="to_world">
			<rotate x="1" angle="90" />
			<scale x="1.5" y="1" z="0.8" />
			<translate y="3" z="0.5" />
		</transform>
		<emitter type="area">
			<rgb name="radiance" value="6, 6, 5.5" />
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
		<rgb name="radiance" value="0.1, 0.1, 0.12" />
	</emitter>
</scene>
