<scene version="3.0.0">
  <shape type="ply">
    <string name="filename" value="does_not_exist.ply"/>
  </shape>
</scene>
