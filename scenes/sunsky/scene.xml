<scene version="3.0.0">
	<!-- A diffuse sphere, a glossy (rough aluminium) sphere, a rough-gold block and a diffuse
	     block on a large diffuse ground under Mitsuba 3's sun-and-sky emitter (Hosek-Wilkie
	     sky, sun disc at 35 degrees elevation, turbidity 4, a greenish ground albedo). The
	     horizon is in view, so the sky itself is compared too. Written for manylight's tests;
	     see ATTRIBUTION.md. -->
	<default name="spp" value="64" />
	<default name="resx" value="96" />
	<default name="resy" value="72" />
	<default name="max_depth" value="6" />
	<default name="turbidity" value="4" />
	<default name="sun_scale" value="1" />
	<integrator type="path">
		<integer name="max_depth" value="$max_depth" />
	</integrator>
	<sensor type="perspective">
		<float name="fov" value="50" />
		<transform name="to_world">
			<lookat origin="0, 1.6, 5.5" target="0, 0.7, 0" up="0, 1, 0" />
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

	<bsdf type="diffuse" id="ground">
		<rgb name="reflectance" value="0.45, 0.42, 0.36" />
	</bsdf>
	<bsdf type="diffuse" id="terracotta">
		<rgb name="reflectance" value="0.7, 0.3, 0.15" />
	</bsdf>
	<bsdf type="roughconductor" id="glossy">
		<string name="material" value="Al" />
		<string name="distribution" value="ggx" />
		<float name="alpha" value="0.2" />
	</bsdf>
	<bsdf type="roughconductor" id="metal">
		<string name="material" value="Au" />
		<string name="distribution" value="ggx" />
		<float name="alpha" value="0.3" />
	</bsdf>
	<bsdf type="diffuse" id="white">
		<rgb name="reflectance" value="0.8, 0.8, 0.78" />
	</bsdf>

	<!-- Ground: 800 x 800, so that its edge lies within a pixel of the horizon. -->
	<shape type="rectangle">
		<transform name="to_world">
			<rotate x="1" angle="-90" />
			<scale x="400" y="1" z="400" />
		</transform>
		<ref id="ground" />
	</shape>
	<shape type="sphere">
		<point name="center" x="-1.3" y="0.6" z="0" />
		<float name="radius" value="0.6" />
		<ref id="terracotta" />
	</shape>
	<shape type="sphere">
		<point name="center" x="0.3" y="0.55" z="0.6" />
		<float name="radius" value="0.55" />
		<ref id="glossy" />
	</shape>
	<shape type="cube">
		<transform name="to_world">
			<scale x="0.4" y="0.4" z="0.4" />
			<rotate y="1" angle="30" />
			<translate x="1.7" y="0.4" z="-0.4" />
		</transform>
		<ref id="metal" />
	</shape>
	<shape type="cube">
		<transform name="to_world">
			<scale x="0.3" y="0.8" z="0.3" />
			<rotate y="1" angle="-20" />
			<translate x="-0.2" y="0.8" z="-1.6" />
		</transform>
		<ref id="white" />
	</shape>

	<!-- The sky's local frame is z up; to_world turns it to y up (local x, the north, stays
	     world x). The sun stands 35 degrees high, behind the scene to the right. -->
	<emitter type="sunsky">
		<vector name="sun_direction" value="0.47, 0.574, -0.67" />
		<float name="turbidity" value="$turbidity" />
		<rgb name="albedo" value="0.2, 0.3, 0.15" />
		<float name="sun_scale" value="$sun_scale" />
		<transform name="to_world">
			<rotate x="1" angle="-90" />
		</transform>
	</emitter>
</scene>
