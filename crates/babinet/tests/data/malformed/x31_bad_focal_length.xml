<scene version="3.0.0">
  <sensor type="perspective">
    <string name="focal_length" value="fifty"/>
  </sensor>
</scene>
