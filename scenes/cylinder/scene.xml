<scene version="3.0.0">
	<!-- Mitsuba 3 `cylinder` shapes: an upright diffuse column, a lying rough-copper tube open
	     towards the camera (its two-sided interior visible), a thin emitting cylinder (an area
	     light on a cylinder, sampled by area) and a checkerboard-textured cylinder whose uvs
	     (phi/2pi, z) show, on a diffuse floor under a dim constant sky. Written for manylight's
	     tests; see ATTRIBUTION.md. -->
	<default name="spp" value="64" />
	<default name="resx" value="96" />
	<default name="resy" value="96" />
	<default name="max_depth" value="8" />
	<integrator type="path">
		<integer name="max_depth" value="$max_depth" />
	</integrator>
	<sensor type="perspective">
		<float name="fov" value="40" />
		<transform name="to_world">
			<lookat origin="0.5, 3.0, 6.0" target="0, 0.6, 0" up="0, 1, 0" />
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
			<rgb name="reflectance" value="0.6, 0.6, 0.55" />
		</bsdf>
	</shape>
	<!-- Upright column given by p0, p1 and radius. -->
	<shape type="cylinder">
		<point name="p0" x="-1.3" y="0" z="-0.4" />
		<point name="p1" x="-1.3" y="1.8" z="-0.4" />
		<float name="radius" value="0.35" />
		<bsdf type="diffuse">
			<rgb name="reflectance" value="0.7, 0.25, 0.15" />
		</bsdf>
	</shape>
	<!-- Lying tube placed by to_world (unit cylinder along z, scaled and rotated), open
	     towards the camera so its inside shows. -->
	<shape type="cylinder">
		<float name="radius" value="0.4" />
		<transform name="to_world">
			<scale z="1.6" />
			<rotate y="1" angle="25" />
			<translate x="0.3" y="0.41" z="-0.6" />
		</transform>
		<bsdf type="twosided">
			<bsdf type="roughconductor">
				<string name="material" value="Cu" />
				<string name="distribution" value="ggx" />
				<float name="alpha" value="0.2" />
			</bsdf>
		</bsdf>
	</shape>
	<!-- Checkerboard on the uvs of a cylinder with flipped normals seen from outside (black
	     from the front, as a one-sided diffuse), next to a normal one. -->
	<shape type="cylinder">
		<point name="p0" x="1.5" y="0" z="0.6" />
		<point name="p1" x="1.5" y="1.2" z="0.6" />
		<float name="radius" value="0.3" />
		<bsdf type="diffuse">
			<texture type="checkerboard" name="reflectance">
				<rgb name="color0" value="0.1, 0.3, 0.7" />
				<rgb name="color1" value="0.8, 0.8, 0.8" />
				<transform name="to_uv">
					<scale x="8" y="3" />
				</transform>
			</texture>
		</bsdf>
	</shape>
	<!-- A thin glowing rod above the scene. -->
	<shape type="cylinder">
		<point name="p0" x="-2" y="2.6" z="0.5" />
		<point name="p1" x="2" y="2.6" z="0.5" />
		<float name="radius" value="0.08" />
		<emitter type="area">
			<rgb name="radiance" value="12, 11, 9" />
		</emitter>
	</shape>
	<emitter type="constant">
		<rgb name="radiance" value="0.15, 0.17, 0.2" />
	</emitter>
</scene>
