<scene version="3.0.0">
  <include filename="x17_include_cycle_b.xml"/>
</scene>
