<?xml version="1.0"?>
<!-- OctoGCS dialect: common.xml plus only what no standard message carries.
     Both the FC (sitl) and the ground station (octogcs) import the one module generated from
     this file (octogcs/dialect/octo.py; regenerate with `make dialect`). docs/mavlink.md
     describes every message and how the standard ones are used. -->
<mavlink>
  <include>common.xml</include>
  <version>1</version>
  <dialect>0</dialect>
  <enums>
    <enum name="OCTO_ALLOCATOR">
      <description>Control-allocation method (the FC parameter CA_METHOD).</description>
      <entry value="0" name="OCTO_ALLOCATOR_FD"><description>Force decomposition, F = W+ u_d (paper 4.1).</description></entry>
      <entry value="1" name="OCTO_ALLOCATOR_NS"><description>Nullspace QP (paper 4.2).</description></entry>
      <entry value="2" name="OCTO_ALLOCATOR_MM"><description>Linearised min-max LP (paper 5.1).</description></entry>
      <entry value="3" name="OCTO_ALLOCATOR_MMX"><description>Exact min-max second-order cone problem (this project).</description></entry>
      <entry value="4" name="OCTO_ALLOCATOR_MN"><description>Min-max neural network, MLP 6-20-10-2 (paper 5.2).</description></entry>
      <entry value="5" name="OCTO_ALLOCATOR_MMDT"><description>Min-max LP with the printed objective max|dT_i| (eq. 37 read literally).</description></entry>
    </enum>
    <enum name="OCTO_ALLOCATION_FLAGS" bitmask="true">
      <description>Conditions the allocator reports (firmware_model AllocationFlags).</description>
      <entry value="1" name="OCTO_ALLOCATION_UNIT_SATURATED"><description>Some unit's thrust exceeds twice the per-motor limit.</description></entry>
      <entry value="2" name="OCTO_ALLOCATION_INFEASIBLE"><description>No allocation within the limits meets u_d.</description></entry>
      <entry value="4" name="OCTO_ALLOCATION_DEGENERATE"><description>Some unit's thrust is about zero; its tilt was held.</description></entry>
      <entry value="8" name="OCTO_ALLOCATION_FALLBACK"><description>The method failed or was rejected; a fallback answered.</description></entry>
      <entry value="16" name="OCTO_ALLOCATION_NOT_CONVERGED"><description>An iterative solver stopped before its tolerance.</description></entry>
      <entry value="32" name="OCTO_ALLOCATION_INVALID_INPUT"><description>u_d was not finite; the last finite u_d was used.</description></entry>
      <entry value="64" name="OCTO_ALLOCATION_UNIT_OUT"><description>A unit is shut down (a failed rotor): the allocation spans the healthy units only.</description></entry>
    </enum>
    <enum name="OCTO_PROFILE_PHASE">
      <description>Phase of the trapezoid attitude profile (MAV_CMD_USER_1).</description>
      <entry value="0" name="OCTO_PROFILE_BEFORE"><description>Waiting for the start delay.</description></entry>
      <entry value="1" name="OCTO_PROFILE_RAMP_UP"><description>Ramping to the amplitude.</description></entry>
      <entry value="2" name="OCTO_PROFILE_HOLD"><description>Holding the amplitude.</description></entry>
      <entry value="3" name="OCTO_PROFILE_RAMP_DOWN"><description>Ramping back to level.</description></entry>
      <entry value="4" name="OCTO_PROFILE_DONE"><description>Finished.</description></entry>
      <entry value="255" name="OCTO_PROFILE_NONE"><description>No profile running.</description></entry>
    </enum>
    <!-- The standard-modes protocol (https://mavlink.io/en/services/standard_modes.html) is in
         development.xml of pymavlink 2.4.50, not yet in its common.xml: its enum and three
         messages are declared here field for field as there, so their ids and CRCs are the
         standard ones and QGC decodes them. Drop them once common.xml carries them. -->
    <!-- Component metadata (https://mavlink.io/en/services/component_information.html): in
         upstream common.xml, absent from pymavlink 2.4.50's; declared field for field. -->
    <enum name="COMP_METADATA_TYPE">
      <description>Metadata types of the general metadata file (common.xml upstream).</description>
      <entry value="0" name="COMP_METADATA_TYPE_GENERAL"><description>The general file, listing the others.</description></entry>
      <entry value="1" name="COMP_METADATA_TYPE_PARAMETER"><description>Parameter metadata.</description></entry>
      <entry value="2" name="COMP_METADATA_TYPE_COMMANDS"><description>Supported commands (WIP upstream).</description></entry>
      <entry value="3" name="COMP_METADATA_TYPE_PERIPHERALS"><description>Non-MAVLink peripherals.</description></entry>
      <entry value="4" name="COMP_METADATA_TYPE_EVENTS"><description>The events interface.</description></entry>
      <entry value="5" name="COMP_METADATA_TYPE_ACTUATORS"><description>Actuator configuration and testing.</description></entry>
    </enum>
    <enum name="MAV_MODE_PROPERTY" bitmask="true">
      <description>Mode properties (development.xml).</description>
      <entry value="1" name="MAV_MODE_PROPERTY_ADVANCED"><description>An advanced mode (a GCS may hide it from beginners).</description></entry>
      <entry value="2" name="MAV_MODE_PROPERTY_NOT_USER_SELECTABLE"><description>Not to be offered for selection (the FC may still enter it, e.g. in a failsafe).</description></entry>
    </enum>
  </enums>
  <messages>
    <message id="397" name="COMPONENT_METADATA">
      <description>Where the component's general metadata file is (a MAVLink FTP URI) and its CRC32, for caching (common.xml upstream); asked for with MAV_CMD_REQUEST_MESSAGE.</description>
      <field type="uint32_t" name="time_boot_ms" units="ms">Time since boot.</field>
      <field type="uint32_t" name="file_crc">CRC32 of the general metadata file.</field>
      <field type="char[100]" name="uri">MAVLink FTP URI of the general metadata file, null-terminated.</field>
    </message>
    <message id="435" name="AVAILABLE_MODES">
      <description>One flight mode the vehicle can fly (development.xml); MAV_CMD_REQUEST_MESSAGE param2 0 asks for every mode, N for the N-th.</description>
      <field type="uint8_t" name="number_modes">How many modes there are.</field>
      <field type="uint8_t" name="mode_index">This mode's index, from 1.</field>
      <field type="uint8_t" name="standard_mode" enum="MAV_STANDARD_MODE">Its standard mode (NON_STANDARD if none).</field>
      <field type="uint32_t" name="custom_mode">Its HEARTBEAT custom_mode.</field>
      <field type="uint32_t" name="properties" enum="MAV_MODE_PROPERTY">Its properties.</field>
      <field type="char[35]" name="mode_name">Its name, null-terminated.</field>
    </message>
    <message id="436" name="CURRENT_MODE">
      <description>The mode flown now (development.xml): on every change and at 0.5 Hz.</description>
      <field type="uint8_t" name="standard_mode" enum="MAV_STANDARD_MODE">Its standard mode (NON_STANDARD if none).</field>
      <field type="uint32_t" name="custom_mode">Its HEARTBEAT custom_mode.</field>
      <field type="uint32_t" name="intended_custom_mode" invalid="0">The custom_mode the user last asked for (different while a failsafe flies another); 0 unknown.</field>
    </message>
    <message id="437" name="AVAILABLE_MODES_MONITOR">
      <description>A new seq means the set of AVAILABLE_MODES changed (development.xml).</description>
      <field type="uint8_t" name="seq">Incremented whenever the available modes change.</field>
    </message>
    <message id="52500" name="OCTO_UNIT_STATE">
      <description>Simulator to FC, with every HIL_SENSOR id 0: the four hinged units (what their IMUs measure), the eight rotor thrusts (ESC telemetry stand-in), the local position and velocity at float precision (HIL_STATE_QUATERNION quantises them to 1e-7 deg and 1 cm/s), and the wind. With HIL_STATE_QUATERNION it is the truth: the FC flies on it only with EKF_TYPE truth.</description>
      <field type="uint64_t" name="time_usec" units="us">Simulation time, equal to the HIL_SENSOR it goes with.</field>
      <field type="float[4]" name="tilt" units="rad">Unit tilt alpha_i about its arm, relative to the body.</field>
      <field type="float[4]" name="tilt_rate" units="rad/s">Unit tilt rate relative to the body.</field>
      <field type="float[4]" name="unit_rate" units="rad/s">Unit inertial rate about its arm (unit gyro): a_i . omega + tilt rate.</field>
      <field type="float[8]" name="motor_thrust" units="N">Rotor thrusts, unit-major.</field>
      <field type="float[3]" name="pos_ned" units="m">Position in the local NED frame of the home point.</field>
      <field type="float[3]" name="vel_ned" units="m/s">Velocity in NED.</field>
      <field type="float[3]" name="wind_ned" units="m/s">Wind velocity at the vehicle, NED (truth, for scoring; the FC never flies on it).</field>
    </message>
    <message id="52501" name="OCTO_CONTROL_STEP">
      <description>FC to ground station, at control steps on a link that asks for it (SET_MESSAGE_INTERVAL; off by default): estimate, setpoint, wrench u_d, the allocation and the unit states, for live plots, logs and scoring.</description>
      <field type="uint64_t" name="time_usec" units="us">Simulation time of the step.</field>
      <field type="float[4]" name="q">Estimated attitude quaternion w, x, y, z (body FRD to NED).</field>
      <field type="float[3]" name="pos_ned" units="m">Estimated position, local NED.</field>
      <field type="float[4]" name="q_sp">Attitude setpoint quaternion w, x, y, z.</field>
      <field type="float[3]" name="pos_sp_ned" units="m">Position setpoint, local NED.</field>
      <field type="float[6]" name="u_d">Desired wrench: body force (N) and moment (N.m), paper eq. 8.</field>
      <field type="float[2]" name="z" units="N">Nullspace coordinates Z.</field>
      <field type="float[4]" name="thrust_sp" units="N">Allocated unit thrust T_i.</field>
      <field type="float[4]" name="tilt_sp" units="rad">Allocated unit tilt alpha_i.</field>
      <field type="float[4]" name="tilt" units="rad">Measured unit tilt.</field>
      <field type="float[8]" name="motor_thrust" units="N">Measured rotor thrusts, unit-major.</field>
      <field type="float" name="alloc_time" units="us">Allocator compute time of this step.</field>
      <field type="uint16_t" name="flags" enum="OCTO_ALLOCATION_FLAGS" display="bitmask">Allocator flags.</field>
      <field type="uint8_t" name="motor_saturated" display="bitmask">Bit m set: rotor m+1's demanded thrust reached the cap.</field>
      <field type="uint8_t" name="allocator" enum="OCTO_ALLOCATOR">Allocator in use.</field>
      <field type="uint8_t" name="profile_phase" enum="OCTO_PROFILE_PHASE">Trapezoid profile phase.</field>
    </message>
    <message id="52502" name="OCTO_UNIT_SENSOR">
      <description>Simulator to FC, with every HIL_SENSOR id 0: what each unit's sub-controller IMU measures (paper 2: an IMU on each unit), with its noise, bias and latency. The FC's estimator reads this, never OCTO_UNIT_STATE's truth.</description>
      <field type="uint64_t" name="time_usec" units="us">Simulation time, equal to the HIL_SENSOR it goes with.</field>
      <field type="float[4]" name="tilt" units="rad">Measured unit tilt alpha_i about its arm, relative to the body.</field>
      <field type="float[4]" name="unit_rate" units="rad/s">Measured unit inertial rate about its arm (unit gyro).</field>
    </message>
    <message id="52503" name="OCTO_GROUND_TRUTH">
      <description>FC to ground station, with the OCTO_CONTROL_STEP of the same step on a link that asks for it (off by default): the simulator's true state, forwarded for scoring and logs only (the FC never controls on it outside EKF_TYPE truth).</description>
      <field type="uint64_t" name="time_usec" units="us">Simulation time of the state.</field>
      <field type="float[4]" name="q">True attitude quaternion w, x, y, z (body FRD to NED).</field>
      <field type="float[3]" name="pos_ned" units="m">True position, local NED of the home point.</field>
      <field type="float[3]" name="vel_ned" units="m/s">True velocity, NED.</field>
      <field type="float[3]" name="rates" units="rad/s">True body rates, FRD.</field>
      <field type="float[4]" name="tilt" units="rad">True unit tilts alpha_i.</field>
      <field type="float[3]" name="wind_ned" units="m/s">Wind velocity at the vehicle, NED (mean plus turbulence and gusts).</field>
    </message>
  </messages>
</mavlink>
