<?xml version="1.0"?>
<!--
  EasyStar-class foam pusher (span 1.37 m, 0.7 kg, rudder/elevator/throttle, NO ailerons) for ssa_sim.

  Written for this project from public facts only (see issue 3): the geometry and mass of the
  EasyStar, and the coefficients of a published DATCOM-style model of the EasyStar 3
  (CD0 0.032, k 0.061, CLalpha 4.84/rad, Cmalpha -0.55, Cmq -6, Cmde -0.68, CYbeta -0.223,
  Clbeta -0.069, Clp -0.40, Cnbeta 0.037, Cnr -0.06, Cndr -0.05, Ixx/Iyy/Izz 0.045/0.038/0.079 slug ft2).
  Values marked "assumed" are our own estimates, chosen to give the published stall speed
  (about 5.5-6 m/s) and a cruise of 10-15 m/s.

  Conventions of this file:
  - Inputs from ssa_sim (the autopilot), all normalised to [-1, 1] / [0, 1]:
      fcs/pitch-cmd-norm  (+ = nose up), fcs/yaw-cmd-norm (+ = nose right), fcs/motor-cmd-norm (0..1).
  - Surface positions use the usual aerodynamic signs: fcs/elevator-pos-rad + = trailing edge down
    (nose down, Cmde < 0); fcs/rudder-pos-rad + = trailing edge left (nose left, Cndr < 0).
  - Thrust: no JSBSim engine (an electric engine with a small propeller was seen to blow up at
    spin-up); the motor is an external force along the body x axis whose magnitude is a table of
    airspeed (m/s) x motor setting, in newtons, converted to lbf (the unit JSBSim expects).
  - No ground contact points: ssa_sim handles ground and obstacle contact itself (crash check in the
    loop) and always starts the aircraft in the air; below the ground plane JSBSim simply keeps
    flying, which is harmless because the loop has already declared a crash.
  ssa_sim reads the tables named "aero/easystar/..." and "propulsion/easystar/thrust-N" back from this
  file (ssa_sim/vehicles/easystar_model.py) to compute theta_max(alpha), so keep those names.
-->
<fdm_config name="easystar" version="2.0" release="BETA"
            xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
            xsi:noNamespaceSchemaLocation="http://jsbsim.sourceforge.net/JSBSim.xsd">

  <fileheader>
    <author>ssa_sim</author>
    <filecreationdate>2026-12-14</filecreationdate>
    <version>1.0</version>
    <description>EasyStar-class rudder/elevator foam pusher with tabulated electric thrust</description>
  </fileheader>

  <metrics>
    <wingarea unit="M2"> 0.26 </wingarea>
    <wingspan unit="M"> 1.37 </wingspan>
    <chord unit="M"> 0.19 </chord>
    <htailarea unit="M2"> 0.045 </htailarea>   <!-- assumed -->
    <htailarm unit="M"> 0.60 </htailarm>       <!-- assumed -->
    <vtailarea unit="M2"> 0.030 </vtailarea>   <!-- assumed -->
    <vtailarm unit="M"> 0.62 </vtailarm>       <!-- assumed -->
    <!-- structural frame: x aft from the nose, y right, z up; moment reference at the CG -->
    <location name="AERORP" unit="M"> <x> 0.30 </x> <y> 0.0 </y> <z> 0.0 </z> </location>
    <location name="EYEPOINT" unit="M"> <x> 0.02 </x> <y> 0.0 </y> <z> 0.0 </z> </location>
    <location name="VRP" unit="M"> <x> 0.30 </x> <y> 0.0 </y> <z> 0.0 </z> </location>
  </metrics>

  <mass_balance>
    <ixx unit="SLUG*FT2"> 0.045 </ixx>
    <iyy unit="SLUG*FT2"> 0.038 </iyy>
    <izz unit="SLUG*FT2"> 0.079 </izz>
    <ixz unit="SLUG*FT2"> 0.0 </ixz>
    <emptywt unit="KG"> 0.70 </emptywt>
    <location name="CG" unit="M"> <x> 0.30 </x> <y> 0.0 </y> <z> 0.0 </z> </location>
  </mass_balance>

  <!-- Deliberately empty: no contact points (see the header). -->
  <ground_reactions/>

  <external_reactions>
    <!-- Electric pusher motor, thrust along body x through the CG. -->
    <force name="thrust" frame="BODY">
      <function>
        <description>Thrust in lbf = 0.2248089 lbf/N x table(airspeed m/s, motor setting) in N</description>
        <product>
          <value> 0.2248089431 </value>
          <table name="propulsion/easystar/thrust-N">
            <!-- T = 5 N x (x - V / 26 m/s) x x, floored at the windmilling drag -0.001 V^2 N (assumed
                 static thrust 5 N, propeller pitch speed 26 m/s) -->
            <independentVar lookup="row">propulsion/easystar/airspeed-mps</independentVar>
            <independentVar lookup="column">fcs/motor-pos-norm</independentVar>
            <tableData>
                       0.00    0.20    0.40    0.60    0.80    1.00
               0.0    0.000   0.200   0.800   1.800   3.200   5.000
               4.0   -0.016   0.046   0.492   1.338   2.585   4.231
               8.0   -0.064  -0.064   0.185   0.877   1.969   3.462
              12.0   -0.144  -0.144  -0.123   0.415   1.354   2.692
              16.0   -0.256  -0.256  -0.256  -0.046   0.738   1.923
              20.0   -0.400  -0.400  -0.400  -0.400   0.123   1.154
              24.0   -0.576  -0.576  -0.576  -0.576  -0.492   0.385
              28.0   -0.784  -0.784  -0.784  -0.784  -0.784  -0.385
              32.0   -1.024  -1.024  -1.024  -1.024  -1.024  -1.024
            </tableData>
          </table>
        </product>
      </function>
      <location unit="M"> <x> 0.30 </x> <y> 0.0 </y> <z> 0.0 </z> </location>
      <direction> <x> 1.0 </x> <y> 0.0 </y> <z> 0.0 </z> </direction>
    </force>
  </external_reactions>

  <flight_control name="easystar">
    <!-- Servo and motor lags are simulated by ssa_sim (vehicles/fixed_wing.py) before these inputs, so
         that a trim sees the surfaces exactly where it puts them. -->
    <property value="0.0"> fcs/pitch-cmd-norm </property>
    <property value="0.0"> fcs/yaw-cmd-norm </property>
    <property value="0.0"> fcs/motor-cmd-norm </property>
    <!-- drag polar constants, read by the DRAG axis and by ssa_sim's theta_max(alpha) -->
    <property value="0.032"> aero/easystar/CD0 </property>
    <property value="0.061"> aero/easystar/k </property>

    <channel name="Pitch">
      <pure_gain name="fcs/elevator-demand-rad">
        <!-- +1 (nose up) = 25 deg trailing edge up = -0.4363 rad -->
        <input> fcs/pitch-cmd-norm </input>
        <gain> -0.4363 </gain>
        <clipto> <min> -0.4363 </min> <max> 0.4363 </max> </clipto>
        <output> fcs/elevator-pos-rad </output>
      </pure_gain>
    </channel>

    <channel name="Yaw">
      <pure_gain name="fcs/rudder-demand-rad">
        <!-- +1 (nose right) = 30 deg trailing edge right = -0.5236 rad -->
        <input> fcs/yaw-cmd-norm </input>
        <gain> -0.5236 </gain>
        <clipto> <min> -0.5236 </min> <max> 0.5236 </max> </clipto>
        <output> fcs/rudder-pos-rad </output>
      </pure_gain>
    </channel>

    <channel name="Motor">
      <fcs_function name="propulsion/easystar/airspeed-mps">
        <function>
          <product> <property> velocities/vt-fps </property> <value> 0.3048 </value> </product>
        </function>
      </fcs_function>
      <pure_gain name="fcs/motor-demand-norm">
        <input> fcs/motor-cmd-norm </input>
        <gain> 1.0 </gain>
        <clipto> <min> 0.0 </min> <max> 1.0 </max> </clipto>
        <output> fcs/motor-pos-norm </output>
      </pure_gain>
    </channel>
  </flight_control>

  <aerodynamics>
    <!-- Non-dimensional rates use b/2V (lateral) and c/2V (longitudinal) from aero/bi2vel, aero/ci2vel. -->

    <axis name="LIFT">
      <function name="aero/force/lift_alpha">
        <description>Lift due to alpha: CL0 0.15 (assumed camber) + 4.84/rad up to the stall</description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <table name="aero/easystar/CL-alpha">
            <independentVar lookup="row"> aero/alpha-rad </independentVar>
            <tableData>
              -1.57   0.00
              -0.60  -0.55
              -0.30  -0.70
              -0.20  -0.75
              -0.10  -0.334
               0.00   0.150
               0.10   0.634
               0.20   1.118
               0.24   1.300
               0.28   1.200
               0.35   1.000
               0.50   0.900
               0.80   0.800
               1.20   0.450
               1.57   0.00
            </tableData>
          </table>
        </product>
      </function>
      <function name="aero/force/lift_q">
        <description>Lift due to pitch rate, CLq 5 (assumed, tail contribution)</description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <property> aero/ci2vel </property>
          <property> velocities/q-aero-rad_sec </property>
          <value> 5.0 </value>
        </product>
      </function>
    </axis>

    <axis name="DRAG">
      <function name="aero/force/drag_polar">
        <description>Parabolic polar CD0 + k CL^2</description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <sum>
            <property> aero/easystar/CD0 </property>
            <product>
              <property> aero/easystar/k </property>
              <property> aero/easystar/CL-alpha </property>
              <property> aero/easystar/CL-alpha </property>
            </product>
          </sum>
        </product>
      </function>
      <function name="aero/force/drag_stall">
        <description>Extra separated-flow drag beyond the stall (assumed)</description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <table name="aero/easystar/CD-stall">
            <independentVar lookup="row"> aero/alpha-rad </independentVar>
            <tableData>
              -1.57   1.20
              -0.60   0.50
              -0.25   0.02
              -0.20   0.00
               0.24   0.00
               0.30   0.05
               0.50   0.30
               1.00   1.00
               1.57   1.20
            </tableData>
          </table>
        </product>
      </function>
      <function name="aero/force/drag_beta">
        <description>Drag due to sideslip, CDbeta2 0.15 (assumed)</description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <property> aero/beta-rad </property>
          <property> aero/beta-rad </property>
          <value> 0.15 </value>
        </product>
      </function>
    </axis>

    <axis name="SIDE">
      <function name="aero/force/side_beta">
        <description>CYbeta -0.223</description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <property> aero/beta-rad </property>
          <value> -0.223 </value>
        </product>
      </function>
      <function name="aero/force/side_rudder">
        <description>CYdr 0.09 (assumed)</description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <property> fcs/rudder-pos-rad </property>
          <value> 0.09 </value>
        </product>
      </function>
    </axis>

    <axis name="ROLL">
      <function name="aero/moment/roll_beta">
        <description>Dihedral effect Clbeta -0.069</description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <property> metrics/bw-ft </property>
          <property> aero/beta-rad </property>
          <value> -0.069 </value>
        </product>
      </function>
      <function name="aero/moment/roll_p">
        <description>Roll damping Clp -0.40</description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <property> metrics/bw-ft </property>
          <property> aero/bi2vel </property>
          <property> velocities/p-aero-rad_sec </property>
          <value> -0.40 </value>
        </product>
      </function>
      <function name="aero/moment/roll_r">
        <description>Roll due to yaw rate Clr 0.06 (assumed, kept below the spiral-stability limit)</description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <property> metrics/bw-ft </property>
          <property> aero/bi2vel </property>
          <property> velocities/r-aero-rad_sec </property>
          <value> 0.06 </value>
        </product>
      </function>
    </axis>

    <axis name="PITCH">
      <function name="aero/moment/pitch_basic">
        <description>Cm0 0.012 (assumed) + Cmalpha -0.55</description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <property> metrics/cbarw-ft </property>
          <sum>
            <value> 0.012 </value>
            <product> <property> aero/alpha-rad </property> <value> -0.55 </value> </product>
          </sum>
        </product>
      </function>
      <function name="aero/moment/pitch_q">
        <description>Pitch damping Cmq -6</description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <property> metrics/cbarw-ft </property>
          <property> aero/ci2vel </property>
          <property> velocities/q-aero-rad_sec </property>
          <value> -6.0 </value>
        </product>
      </function>
      <function name="aero/moment/pitch_elevator">
        <description>Elevator power Cmde -0.68</description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <property> metrics/cbarw-ft </property>
          <property> fcs/elevator-pos-rad </property>
          <value> -0.68 </value>
        </product>
      </function>
    </axis>

    <axis name="YAW">
      <function name="aero/moment/yaw_beta">
        <description>Weathercock stability Cnbeta 0.037</description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <property> metrics/bw-ft </property>
          <property> aero/beta-rad </property>
          <value> 0.037 </value>
        </product>
      </function>
      <function name="aero/moment/yaw_r">
        <description>Yaw damping Cnr -0.06</description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <property> metrics/bw-ft </property>
          <property> aero/bi2vel </property>
          <property> velocities/r-aero-rad_sec </property>
          <value> -0.06 </value>
        </product>
      </function>
      <function name="aero/moment/yaw_p">
        <description>Adverse yaw due to roll rate Cnp -0.03 (assumed)</description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <property> metrics/bw-ft </property>
          <property> aero/bi2vel </property>
          <property> velocities/p-aero-rad_sec </property>
          <value> -0.03 </value>
        </product>
      </function>
      <function name="aero/moment/yaw_rudder">
        <description>Rudder power Cndr -0.05</description>
        <product>
          <property> aero/qbar-psf </property>
          <property> metrics/Sw-sqft </property>
          <property> metrics/bw-ft </property>
          <property> fcs/rudder-pos-rad </property>
          <value> -0.05 </value>
        </product>
      </function>
    </axis>
  </aerodynamics>
</fdm_config>
