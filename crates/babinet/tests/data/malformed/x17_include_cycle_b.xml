<scene version="3.0.0">


  <include filename="x16_include_cycle_a.xml"/>
</scene>
