<scene version="3.0.0">
  <shape type="sphere" id="ball"/>
  <shape type="rectangle">
    <ref id="ball"/>
  </shape>
</scene>
