<scene version="3.0.0">
  <sensor type="perspective">
    <sampler type="stratified"/>
  </sensor>
</scene>
