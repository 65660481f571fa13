<scene version="3.0.0">
  <!-- café -->
</scene>
