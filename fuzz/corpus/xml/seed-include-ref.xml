<scene version="3.0.0">
  <sensor type="perspective"><float name="fov" value="40"/>
    <transform name="to_world"><lookat origin="0 2 5" target="0 0 0" up="0 1 0"/></transform>
    <sampler type="independent"><integer name="sample_count" value="4"/></sampler>
    <film type="hdrfilm"><integer name="width" value="8"/><integer name="height" value="8"/></film>
  </sensor>
  <include filename="inc.xml"/>
  <shape type="obj"><string name="filename" value="mesh.obj"/><ref id="inc_white"/>
    <emitter type="area"><rgb name="radiance" value="2"/></emitter></shape>
</scene>