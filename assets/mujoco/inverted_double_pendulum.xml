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
  <!-- Sized from what the model can use: no contacts (contype 0 everywhere), one limited joint of at
       most a row.
       MuJoCo's defaults (500 constraint rows, 100 contacts) make every mjData 3.2 MB,
       almost all of it the 500 x 500 constraint matrix, which the oracle check's thousands of copies
       hold at once. A full contact or constraint buffer would drop contacts silently, so MujocoEnv aborts
       on MuJoCo's warning; a full stack is MuJoCo's hard error. tests/envs/mujoco/model_sizes_test.cc
       fails when the rows, contacts or stack a model uses come within half of these sizes. -->
  <size njmax="16" nconmax="4" nstack="500"/>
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
