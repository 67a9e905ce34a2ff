<scene version="0.5.0">
  <shape type="sphere"><float name="radius" value="1"/>
    <bsdf type="phong"><float name="exponent" value="30"/></bsdf></shape>
  <emitter type="constant"/>
</scene>