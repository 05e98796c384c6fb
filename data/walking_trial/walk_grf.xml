<?xml version="1.0" encoding="UTF-8"?>
<!-- The built-in walking trial's force plates (made by osc: data/walking_trial/README.md). -->
<OpenSimDocument Version="30000">
  <ExternalLoads name="walking_trial">
    <objects>
      <ExternalForce name="calcn_r_plate0">
        <isDisabled>false</isDisabled>
        <applied_to_body>calcn_r</applied_to_body>
        <force_expressed_in_body>ground</force_expressed_in_body>
        <point_expressed_in_body>ground</point_expressed_in_body>
        <force_identifier>ground_force_v</force_identifier>
        <point_identifier>ground_force_p</point_identifier>
        <torque_identifier>ground_torque_</torque_identifier>
      </ExternalForce>
      <ExternalForce name="calcn_l_plate1">
        <isDisabled>false</isDisabled>
        <applied_to_body>calcn_l</applied_to_body>
        <force_expressed_in_body>ground</force_expressed_in_body>
        <point_expressed_in_body>ground</point_expressed_in_body>
        <force_identifier>1_ground_force_v</force_identifier>
        <point_identifier>1_ground_force_p</point_identifier>
        <torque_identifier>1_ground_torque_</torque_identifier>
      </ExternalForce>
    </objects>
    <datafile>walk_grf.mot</datafile>
  </ExternalLoads>
</OpenSimDocument>
