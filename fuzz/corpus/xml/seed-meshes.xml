<scene version="3.0.0">
  <sensor type="perspective"><float name="fov" value="40"/>
    <transform name="to_world"><lookat origin="0 2 5" target="0 0 0" up="0 1 0"/></transform>
    <sampler type="independent"><integer name="sample_count" value="4"/></sampler>
    <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film>
  </sensor>
  <bsdf type="roughconductor" id="m"><string name="material" value="Au"/>
    <texture type="checkerboard" name="alpha"/></bsdf>
  <shape type="ply"><string name="filename" value="mesh.ply"/><ref id="m"/></shape>
  <shape type="ply"><string name="filename" value="cube.ply"/><ref id="m"/></shape>
  <shape type="serialized"><string name="filename" value="mesh.serialized"/>
    <integer name="shape_index" value="1"/>
    <bsdf type="diffuse"><texture type="bitmap" name="reflectance"><string name="filename" value="tex.png"/></texture></bsdf></shape>
  <shape type="rectangle"><emitter type="area"><texture type="bitmap" name="radiance">
    <string name="filename" value="tex.exr"/></texture></emitter></shape>
  <emitter type="point"><point name="position" value="0 3 0"/></emitter>
</scene>