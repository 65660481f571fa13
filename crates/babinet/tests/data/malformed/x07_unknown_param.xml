<scene version="3.0.0">
  <bsdf type="diffuse">
    <float name="reflectanse" value="0.5"/>
  </bsdf>
</scene>
