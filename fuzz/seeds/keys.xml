<multimorph-animation version="1" objects="3" interpolation="cubic" mode="average" base="0" coordinates="wachspress">
  <object name="a"/><object name="b"/><object name="c"/>
  <key time="0" weights="1,0,0"/>
  <key time="0.5" point="0.2,0.1"/>
  <key time="1" weights="0,0.5,1"/>
</multimorph-animation>
