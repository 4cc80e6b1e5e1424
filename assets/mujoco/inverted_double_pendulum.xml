<!-- InvertedDoublePendulum (Gymnasium InvertedDoublePendulum-v4/v5), authored for THOR-cpp from the physical
     description in docs/tasks.md §7: a cart on a slider rail carrying two hinged poles, with a
     "tip" site on top of the second pole. Note the tiny +x gravity component. Every geom has contype 0: no
     contacts. The custom frame_skip entry mirrors Gymnasium's file; the env ignores it (it uses 5). -->
<mujoco model="inverted_double_pendulum">
  <compiler angle="degree" coordinate="local" inertiafromgeom="true"/>
  <custom>
    <numeric name="frame_skip" data="2"/>
  </custom>
  <option timestep="0.01" gravity="1e-5 0 -9.81" integrator="RK4"/>
  <!-- MuJoCo's default stack, sized for 500 constraints, is 10 MB of every mjData; these models use at most a few
       hundred numbers of it, and running out is MuJoCo's hard error, never a silent change of the dynamics -->
  <size nstack="100000"/>
  <default>
    <joint damping="0.05"/>
    <geom contype="0" friction="1 0.1 0.1" rgba="0.7 0.7 0 1"/>
  </default>
  <worldbody>
    <geom name="floor" type="plane" pos="0 0 -3" size="40 40 40" rgba="0.8 0.9 0.8 1"/>
    <geom name="rail" type="capsule" pos="0 0 0" quat="0.707 0 0.707 0" size="0.02 1" rgba="0.3 0.3 0.7 1"/>
    <body name="cart" pos="0 0 0">
      <joint name="slider" type="slide" axis="1 0 0" pos="0 0 0" limited="true" range="-1 1" margin="0.01"/>
      <geom name="cart" type="capsule" pos="0 0 0" quat="0.707 0 0.707 0" size="0.1 0.1"/>
      <body name="pole" pos="0 0 0">
        <joint name="hinge" type="hinge" axis="0 1 0" pos="0 0 0"/>
        <geom name="cpole" type="capsule" fromto="0 0 0 0 0 0.6" size="0.045 0.3" rgba="0 0.7 0.7 1"/>
        <body name="pole2" pos="0 0 0.6">
          <joint name="hinge2" type="hinge" axis="0 1 0" pos="0 0 0"/>
          <geom name="cpole2" type="capsule" fromto="0 0 0 0 0 0.6" size="0.045 0.3" rgba="0 0.7 0.7 1"/>
          <site name="tip" pos="0 0 0.6" size="0.01 0.01"/>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="slide" joint="slider" gear="500" ctrllimited="true" ctrlrange="-1 1"/>
  </actuator>
</mujoco>
