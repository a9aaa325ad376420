<?xml version="1.0"?>
<robot name="half_written">
  <link name="base_link">
</robot>
