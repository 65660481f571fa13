<scene version="3.0.0">
  <integrator type="ptracer">
    <float name="fsd_search_radius" value="1000"/>
  </integrator>
</scene>
