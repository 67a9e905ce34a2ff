<scene version="3.0.0">
	<!-- Two panels facing the camera, lit by a rectangular area light above them at a grazing
	     angle (about 76 degrees from their normal) so that their relief shows: on the left a
	     rough gold conductor with a bump map (height.png, smooth domes and dimples), on the right
	     diffuse tiles with a normal map (tiles.png, bevelled tile edges) inside a twosided.
	     Both maps are 8-bit and read raw; make_maps.py writes them. Written for manylight's
	     tests; see ATTRIBUTION.md. -->
	<default name="spp" value="64" />
	<default name="resx" value="128" />
	<default name="resy" value="64" />
	<default name="max_depth" value="3" />
	<default name="bump_scale" value="0.05" />
	<integrator type="path">
		<integer name="max_depth" value="$max_depth" />
	</integrator>
	<sensor type="perspective">
		<float name="fov" value="45" />
		<transform name="to_world">
			<lookat origin="0, 0, 5.5" target="0, 0, 0" up="0, 1, 0" />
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

	<!-- Bump-mapped rough gold: the height gradient times bump_scale (per unit uv; the panel's
	     dp/du has length 2) tilts the normal by up to about 17 degrees. -->
	<shape type="rectangle">
		<transform name="to_world">
			<translate x="-1.1" y="0" z="0" />
		</transform>
		<bsdf type="bumpmap">
			<texture name="arbitrary" type="bitmap">
				<string name="filename" value="height.png" />
				<boolean name="raw" value="true" />
			</texture>
			<float name="scale" value="$bump_scale" />
			<bsdf type="roughconductor">
				<string name="material" value="Au" />
				<string name="distribution" value="ggx" />
				<float name="alpha" value="0.25" />
			</bsdf>
		</bsdf>
	</shape>

	<!-- Normal-mapped diffuse tiles. -->
	<shape type="rectangle">
		<transform name="to_world">
			<translate x="1.1" y="0" z="0" />
		</transform>
		<bsdf type="twosided">
			<bsdf type="normalmap">
				<texture name="normalmap" type="bitmap">
					<string name="filename" value="tiles.png" />
					<boolean name="raw" value="true" />
				</texture>
				<bsdf type="diffuse">
					<rgb name="reflectance" value="0.75, 0.7, 0.6" />
				</bsdf>
			</bsdf>
		</bsdf>
	</shape>

	<!-- The light: a 3 x 0.6 rectangle 4 above and 1 in front of the panels, facing them. -->
	<shape type="rectangle">
		<transform name="to_world">
			<scale x="1.5" y="0.3" z="1" />
			<lookat origin="0, 4, 1" target="0, 0, 0" up="0, 0, -1" />
		</transform>
		<emitter type="area">
			<rgb name="radiance" value="40, 38, 34" />
		</emitter>
	</shape>
	<!-- A dim sky, so that nothing is exactly black. -->
	<emitter type="constant">
		<rgb name="radiance" value="0.02, 0.02, 0.025" />
	</emitter>
</scene>
