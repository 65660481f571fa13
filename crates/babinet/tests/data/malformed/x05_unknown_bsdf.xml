<scene version="3.0.0">
  <bsdf type="roughconductor" id="metal"/>
</scene>
