<!-- InvertedPendulum (Gymnasium InvertedPendulum-v4/v5), authored for THOR-cpp from the physical description
     in docs/tasks.md §6: a cart on a slider rail carrying a hinged pole. Every geom has contype 0,
     so no contacts are ever generated; the 0.001 tilt of the pole makes it fall without a push. -->
<mujoco model="inverted_pendulum">
  <compiler angle="degree" inertiafromgeom="true"/>
  <option timestep="0.02" gravity="0 0 -9.81" integrator="RK4"/>
  <!-- Sized from what the model can use: no contacts (contype 0 everywhere), two limited joints of at
       most a row each.
       MuJoCo's defaults (500 constraint rows, 100 contacts) make every mjData 3.2 MB,
       almost all of it the 500 x 500 constraint matrix, which the oracle check's thousands of copies
       hold at once. A full contact or constraint buffer would drop contacts silently, so MujocoEnv aborts
       on MuJoCo's warning; a full stack is MuJoCo's hard error. tests/envs/mujoco/model_sizes_test.cc
       fails when the rows, contacts or stack a model uses come within half of these sizes. -->
  <size njmax="16" nconmax="4" nstack="500"/>
  <default>
    <joint armature="0" damping="1" limited="true"/>
    <geom contype="0" friction="1 0.1 0.1" rgba="0.7 0.7 0 1"/>
    <motor ctrlrange="-3 3"/>
  </default>
  <worldbody>
    <geom name="rail" type="capsule" pos="0 0 0" quat="0.707 0 0.707 0" size="0.02 1" rgba="0.3 0.3 0.7 1"/>
    <body name="cart" pos="0 0 0">
      <joint name="slider" type="slide" axis="1 0 0" pos="0 0 0" limited="true" range="-1 1"/>
      <geom name="cart" type="capsule" pos="0 0 0" quat="0.707 0 0.707 0" size="0.1 0.1"/>
      <body name="pole" pos="0 0 0">
        <joint name="hinge" type="hinge" axis="0 1 0" pos="0 0 0" range="-90 90"/>
        <geom name="cpole" type="capsule" fromto="0 0 0 0.001 0 0.6" size="0.049 0.3" rgba="0 0.7 0.7 1"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="slide" joint="slider" gear="100" ctrllimited="true" ctrlrange="-3 3"/>
  </actuator>
</mujoco>
