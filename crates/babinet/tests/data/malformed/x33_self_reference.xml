<scene version="3.0.0">
  <bsdf type="twosided" id="loop">
    <ref id="loop"/>
  </bsdf>
</scene>
