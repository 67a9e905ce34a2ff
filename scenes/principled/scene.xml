<scene version="3.0.0">
	<!-- Mitsuba 3's principled BSDFs: a row of six spheres, each a different `principled`
	     configuration (defaults, anisotropic metal, rough glass, clearcoat with sheen and
	     flatness, every lobe at once, textured metallic and base colour), and two
	     `principledthin` sheets lit from behind, on a diffuse floor under an area light, with a
	     back light and a dim constant sky. Written for manylight's tests; see ATTRIBUTION.md. -->
	<default name="spp" value="64" />
	<default name="resx" value="128" />
	<default name="resy" value="96" />
	<default name="max_depth" value="8" />
	<integrator type="path">
		<integer name="max_depth" value="$max_depth" />
	</integrator>
	<sensor type="perspective">
		<float name="fov" value="52" />
		<transform name="to_world">
			<lookat origin="0, 2.2, 6.2" target="0, 0.55, 0" up="0, 1, 0" />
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

	<bsdf type="twosided" id="floor">
		<bsdf type="diffuse">
			<rgb name="reflectance" value="0.55, 0.55, 0.5" />
		</bsdf>
	</bsdf>

	<!-- 1: Mitsuba's defaults (roughness 0.5, specular 0.5) with a coloured base. -->
	<bsdf type="principled" id="p_default">
		<rgb name="base_color" value="0.75, 0.15, 0.1" />
	</bsdf>
	<!-- 2: anisotropic metal. -->
	<bsdf type="principled" id="p_metal">
		<rgb name="base_color" value="0.95, 0.7, 0.35" />
		<float name="metallic" value="1" />
		<float name="roughness" value="0.35" />
		<float name="anisotropic" value="0.7" />
	</bsdf>
	<!-- 3: rough glass (transmissive main lobe). -->
	<bsdf type="principled" id="p_glass">
		<rgb name="base_color" value="0.8, 0.95, 1.0" />
		<float name="spec_trans" value="0.9" />
		<float name="roughness" value="0.35" />
		<float name="eta" value="1.5" />
	</bsdf>
	<!-- 4: clearcoat over a dark rough diffuse base (velvet-like: the sheen shows at its rim)
	     with flatness and spec_tint. -->
	<bsdf type="principled" id="p_coat">
		<rgb name="base_color" value="0.03, 0.05, 0.16" />
		<float name="roughness" value="0.7" />
		<float name="clearcoat" value="1" />
		<float name="clearcoat_gloss" value="0.8" />
		<float name="sheen" value="1" />
		<float name="sheen_tint" value="0.5" />
		<float name="flatness" value="0.5" />
		<float name="spec_tint" value="0.5" />
	</bsdf>
	<!-- 5: Mitsuba's documentation example (every lobe). -->
	<bsdf type="principled" id="p_all">
		<rgb name="base_color" value="1.0, 1.0, 1.0" />
		<float name="metallic" value="0.7" />
		<float name="specular" value="0.6" />
		<float name="roughness" value="0.2" />
		<float name="spec_tint" value="0.4" />
		<float name="anisotropic" value="0.5" />
		<float name="sheen" value="0.3" />
		<float name="sheen_tint" value="0.2" />
		<float name="clearcoat" value="0.6" />
		<float name="clearcoat_gloss" value="0.3" />
		<float name="spec_trans" value="0.4" />
	</bsdf>
	<!-- 6: textured metallic and base colour (checkerboards). -->
	<bsdf type="principled" id="p_textured">
		<texture type="checkerboard" name="base_color">
			<rgb name="color0" value="0.9, 0.85, 0.2" />
			<rgb name="color1" value="0.1, 0.5, 0.3" />
			<transform name="to_uv">
				<scale x="6" y="3" />
			</transform>
		</texture>
		<texture type="checkerboard" name="metallic">
			<rgb name="color0" value="1" />
			<rgb name="color1" value="0" />
			<transform name="to_uv">
				<scale x="6" y="3" />
			</transform>
		</texture>
		<float name="roughness" value="0.3" />
	</bsdf>
	<!-- Thin sheets: a translucent leaf (diffuse transmission) and a frosted film (glossy). -->
	<bsdf type="principledthin" id="t_leaf">
		<rgb name="base_color" value="0.3, 0.7, 0.15" />
		<float name="diff_trans" value="1.2" />
		<float name="spec_trans" value="0.2" />
		<float name="roughness" value="0.5" />
		<float name="sheen" value="0.5" />
	</bsdf>
	<bsdf type="principledthin" id="t_film">
		<rgb name="base_color" value="0.95, 0.6, 0.5" />
		<float name="spec_trans" value="0.8" />
		<float name="eta" value="1.33" />
		<float name="roughness" value="0.3" />
		<float name="anisotropic" value="0.4" />
		<float name="spec_tint" value="0.5" />
		<float name="diff_trans" value="0.6" />
	</bsdf>

	<shape type="rectangle">
		<transform name="to_world">
			<rotate x="1" angle="-90" />
			<scale x="5" y="1" z="4" />
		</transform>
		<ref id="floor" />
	</shape>

	<shape type="sphere">
		<point name="center" x="-2.5" y="0.45" z="0" />
		<float name="radius" value="0.45" />
		<ref id="p_default" />
	</shape>
	<shape type="sphere">
		<point name="center" x="-1.5" y="0.45" z="0" />
		<float name="radius" value="0.45" />
		<ref id="p_metal" />
	</shape>
	<shape type="sphere">
		<point name="center" x="-0.5" y="0.45" z="0" />
		<float name="radius" value="0.45" />
		<ref id="p_glass" />
	</shape>
	<shape type="sphere">
		<point name="center" x="0.5" y="0.45" z="0" />
		<float name="radius" value="0.45" />
		<ref id="p_coat" />
	</shape>
	<shape type="sphere">
		<point name="center" x="1.5" y="0.45" z="0" />
		<float name="radius" value="0.45" />
		<ref id="p_all" />
	</shape>
	<shape type="sphere">
		<point name="center" x="2.5" y="0.45" z="0" />
		<float name="radius" value="0.45" />
		<ref id="p_textured" />
	</shape>

	<!-- The two sheets stand behind the row, facing the camera, with the back light behind them. -->
	<shape type="rectangle">
		<transform name="to_world">
			<scale x="0.7" y="0.55" z="1" />
			<rotate y="1" angle="15" />
			<translate x="-1.1" y="1.25" z="-1.4" />
		</transform>
		<ref id="t_leaf" />
	</shape>
	<shape type="rectangle">
		<transform name="to_world">
			<scale x="0.7" y="0.55" z="1" />
			<rotate y="1" angle="-15" />
			<translate x="1.1" y="1.25" z="-1.4" />
		</transform>
		<ref id="t_film" />
	</shape>

	<!-- Key light above the row, facing down. -->
	<shape type="rectangle">
		<transform name="to_world">
			<rotate x="1" angle="90" />
			<scale x="1.6" y="1" z="0.8" />
			<translate x="0" y="4" z="0.8" />
		</transform>
		<emitter type="area">
			<rgb name="radiance" value="5, 4.7, 4.3" />
		</emitter>
	</shape>
	<!-- Back light behind the sheets, tilted down towards them. -->
	<shape type="rectangle">
		<transform name="to_world">
			<scale x="2.6" y="0.5" z="1" />
			<rotate x="1" angle="25" />
			<translate x="0" y="1.9" z="-2.6" />
		</transform>
		<emitter type="area">
			<rgb name="radiance" value="1.5, 1.6, 2.0" />
		</emitter>
	</shape>
	<emitter type="constant">
		<rgb name="radiance" value="0.08, 0.09, 0.11" />
	</emitter>
</scene>
