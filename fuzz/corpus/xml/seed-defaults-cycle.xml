<scene version="3.0.0">
  <default name="a" value="$b"/><default name="b" value="$a"/>
  <bsdf type="diffuse" id="x"><ref id="y"/></bsdf>
  <bsdf type="twosided" id="y"><ref id="x"/></bsdf>
  <shape type="sphere"><float name="radius" value="$a"/><ref id="nowhere"/></shape>
</scene>