<scene version="3.0.0">
  <sensor type="perspective">
    <film type="hdrfilm">
      <rfilter type="gaussian">
        <float name="stddev" value="1e-200"/>
      </rfilter>
    </film>
  </sensor>
</scene>
