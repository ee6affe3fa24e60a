<?xml version="1.0"?>
<!-- 64 nested <x> elements inside the robot, 65 levels: one more than a URDF may nest
     (a hundred thousand overflowed the XML parser's stack, found by the urdf fuzz target's session) -->
<robot name="deep">
  <link name="base"/>
  <x><x><x><x><x><x><x><x><x><x><x><x><x><x><x><x><x><x><x><x><x><x><x><x><x><x><x><x><x><x><x><x><x><x><x><x><x><x><x><x><x><x><x><x><x><x><x><x><x><x><x><x><x><x><x><x><x><x><x><x><x><x><x><x>
  </x></x></x></x></x></x></x></x></x></x></x></x></x></x></x></x></x></x></x></x></x></x></x></x></x></x></x></x></x></x></x></x></x></x></x></x></x></x></x></x></x></x></x></x></x></x></x></x></x></x></x></x></x></x></x></x></x></x></x></x></x></x></x></x>
</robot>
