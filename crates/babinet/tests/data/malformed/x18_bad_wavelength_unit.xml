<scene version="3.0.0">
  <sensor type="perspective">
    <film type="hdrfilm">
      <string name="wavelength" value="500parsec"/>
    </film>
  </sensor>
</scene>
