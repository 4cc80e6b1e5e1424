<!-- Swimmer (Gymnasium Swimmer-v4/v5), authored for THOR-cpp from the physical description in
     docs/tasks.md §8: three capsule segments in a viscous, dense fluid (MuJoCo's inertia-box
     fluid model, density 4000, viscosity 0.1), moving in the plane. The torso frame origin is the centre of
     the middle segment. No contacts: body geoms have contype = conaffinity = 0, the floor is visual only. -->
<mujoco model="swimmer">
  <compiler angle="degree" coordinate="local" inertiafromgeom="true"/>
  <option timestep="0.01" density="4000" viscosity="0.1" integrator="RK4"/>
  <!-- Sized from what the model can use: no contacts (contype = conaffinity = 0), two limited joints of
       at most a row each.
       MuJoCo's defaults (500 constraint rows, 100 contacts) make every mjData 3.2 MB,
       almost all of it the 500 x 500 constraint matrix, which the oracle check's thousands of copies
       hold at once. A full contact or constraint buffer would drop contacts silently, so MujocoEnv aborts
       on MuJoCo's warning; a full stack is MuJoCo's hard error. tests/envs/mujoco/model_sizes_test.cc
       fails when the rows, contacts or stack a model uses come within half of these sizes. -->
  <size njmax="16" nconmax="4" nstack="1000"/>
  <default>
    <joint armature="0.1"/>
    <geom contype="0" conaffinity="0" condim="1" rgba="0.8 0.6 0.4 1"/>
  </default>
  <worldbody>
    <geom name="floor" type="plane" pos="0 0 -0.1" size="40 40 0.1" conaffinity="0" condim="3" rgba="0.8 0.9 0.8 1"/>
    <body name="torso" pos="0 0 0">
      <geom name="torso_geom" type="capsule" fromto="1.5 0 0 0.5 0 0" size="0.1" density="1000"/>
      <joint name="slider1" type="slide" axis="1 0 0" pos="0 0 0"/>
      <joint name="slider2" type="slide" axis="0 1 0" pos="0 0 0"/>
      <joint name="free_body_rot" type="hinge" axis="0 0 1" pos="0 0 0"/>
      <body name="mid" pos="0.5 0 0">
        <geom name="mid_geom" type="capsule" fromto="0 0 0 -1 0 0" size="0.1" density="1000"/>
        <joint name="motor1_rot" type="hinge" axis="0 0 1" pos="0 0 0" limited="true" range="-100 100"/>
        <body name="back" pos="-1 0 0">
          <geom name="back_geom" type="capsule" fromto="0 0 0 -1 0 0" size="0.1" density="1000"/>
          <joint name="motor2_rot" type="hinge" axis="0 0 1" pos="0 0 0" limited="true" range="-100 100"/>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor joint="motor1_rot" gear="150" ctrllimited="true" ctrlrange="-1 1"/>
    <motor joint="motor2_rot" gear="150" ctrllimited="true" ctrlrange="-1 1"/>
  </actuator>
</mujoco>
