<scene version="3.0.0">
  <emitter type="point">
    <spectrum name="intensity" type="lines" value="500:1.0"/>
  </emitter>
</scene>
