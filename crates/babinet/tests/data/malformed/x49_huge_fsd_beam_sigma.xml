<scene version="3.0.0">
  <integrator type="bdpt">
    <float name="fsd_beam_sigma" value="1e200"/>
  </integrator>
</scene>
