<scene version="3.0.0">
  <shape type="sphere">
    <float value="1"/>
  </shape>
</scene>
