<scene version="3.0.0">
  <bsdf type="diffuse">
    <spectrum name="reflectance" value="500:0.5, 400:0.6"/>
  </bsdf>
</scene>
