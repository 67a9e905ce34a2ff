<scene version="3.0.0">
	<!-- Four coated spheres on a grey floor under a plain white `constant` sky, for roughplastic's
	     diffuse-lobe weighting (Mitsuba 3's tabulated rough transmittance and internal
	     reflectance). Left to right: GGX alpha 0.2 with defaults otherwise (the sphere of the
	     report that manylight was 2-3 % too bright); Beckmann alpha 0.1 (the defaults), nonlinear,
	     checkerboard diffuse texture; GGX alpha 0.45, int_ior 1.7 over ext_ior 1.2, specular 0.6;
	     smooth `plastic` as a control. Written for manylight's tests. -->
	<default name="spp" value="64" />
	<default name="resx" value="96" />
	<default name="resy" value="64" />
	<default name="max_depth" value="8" />
	<integrator type="path">
		<integer name="max_depth" value="$max_depth" />
	</integrator>
	<sensor type="perspective">
		<float name="fov" value="45" />
		<transform name="to_world">
			<lookat origin="0, 1.5, 4.4" target="0, 0.45, 0" up="0, 1, 0" />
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

	<bsdf type="roughplastic" id="ggx02">
		<string name="distribution" value="ggx" />
		<float name="alpha" value="0.2" />
		<rgb name="diffuse_reflectance" value="0.1, 0.25, 0.6" />
	</bsdf>
	<bsdf type="roughplastic" id="beckmann_nonlinear">
		<boolean name="nonlinear" value="true" />
		<texture type="checkerboard" name="diffuse_reflectance">
			<rgb name="color0" value="0.7, 0.2, 0.1" />
			<rgb name="color1" value="0.9, 0.85, 0.7" />
			<transform name="to_uv">
				<scale x="8" y="4" />
			</transform>
		</texture>
	</bsdf>
	<bsdf type="roughplastic" id="ggx045">
		<string name="distribution" value="ggx" />
		<float name="alpha" value="0.45" />
		<float name="int_ior" value="1.7" />
		<float name="ext_ior" value="1.2" />
		<rgb name="specular_reflectance" value="0.6, 0.6, 0.6" />
		<rgb name="diffuse_reflectance" value="0.2, 0.6, 0.3" />
	</bsdf>
	<bsdf type="plastic" id="smooth">
		<rgb name="diffuse_reflectance" value="0.1, 0.25, 0.6" />
	</bsdf>
	<bsdf type="diffuse" id="floor">
		<rgb name="reflectance" value="0.5, 0.5, 0.5" />
	</bsdf>

	<shape type="sphere">
		<point name="center" x="-1.65" y="0.5" z="0" />
		<float name="radius" value="0.5" />
		<ref id="ggx02" />
	</shape>
	<shape type="sphere">
		<point name="center" x="-0.55" y="0.5" z="0" />
		<float name="radius" value="0.5" />
		<ref id="beckmann_nonlinear" />
	</shape>
	<shape type="sphere">
		<point name="center" x="0.55" y="0.5" z="0" />
		<float name="radius" value="0.5" />
		<ref id="ggx045" />
	</shape>
	<shape type="sphere">
		<point name="center" x="1.65" y="0.5" z="0" />
		<float name="radius" value="0.5" />
		<ref id="smooth" />
	</shape>
	<shape type="rectangle">
		<transform name="to_world">
			<rotate x="1" angle="-90" />
			<scale x="4" y="1" z="3" />
		</transform>
		<ref id="floor" />
	</shape>

	<emitter type="constant">
		<rgb name="radiance" value="1, 1, 1" />
	</emitter>
</scene>
