<scene version="3.0.0">
  <bsdf type="twosided">
    <bsdf type="diffuse"/>
    <bsdf type="diffuse"/>
    <bsdf type="diffuse"/>
  </bsdf>
</scene>
