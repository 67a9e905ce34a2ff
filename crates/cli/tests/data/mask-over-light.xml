<scene version="3.0.0">
	<!-- A 3×3 masked two-sided diffuse (opacity 0.6) 1 unit in front of a 2×2 area light of
	     radiance 5 that names no BSDF, under a constant environment of 0.2; the film sees only
	     the middle of the mask. Written for manylight's tests (issue 33's mask case). -->
	<sensor type="perspective">
		<float name="fov" value="5"/>
		<transform name="to_world"><lookat origin="0, 0, 6" target="0, 0, 0" up="0, 1, 0"/></transform>
		<sampler type="independent"><integer name="sample_count" value="256"/></sampler>
		<film type="hdrfilm"><integer name="width" value="16"/><integer name="height" value="16"/><rfilter type="box"/></film>
	</sensor>
	<integrator type="path"><integer name="max_depth" value="8"/></integrator>
	<emitter type="constant"><rgb name="radiance" value="0.2"/></emitter>
	<shape type="rectangle">
		<transform name="to_world"><scale value="1.5"/></transform>
		<bsdf type="mask">
			<float name="opacity" value="0.6"/>
			<bsdf type="twosided"><bsdf type="diffuse"><rgb name="reflectance" value="0.6, 0.5, 0.4"/></bsdf></bsdf>
		</bsdf>
	</shape>
	<shape type="rectangle">
		<transform name="to_world"><translate z="-1"/></transform>
		<emitter type="area"><rgb name="radiance" value="5"/></emitter>
	</shape>
</scene>
