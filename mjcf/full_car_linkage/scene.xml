<!-- For viewing only, with the corner attached (README.md: the file alone has no
     corner, suspga adds it from the scenario's hardpoints). -->
<mujoco model="full_car_linkage scene">
  <include file="full_car_linkage.xml"/>

  <statistic center="0 0.5 0.3" extent="3.5"/>

  <visual>
    <headlight diffuse="0.6 0.6 0.6" ambient="0.3 0.3 0.3" specular="0 0 0"/>
    <global azimuth="180" elevation="-15"/>
  </visual>

  <worldbody>
    <light pos="0 0 3" dir="0 0 -1" directional="true"/>
  </worldbody>
</mujoco>
