<?xml version="1.0" encoding="UTF-8"?>
<!-- Hand-written WITSML 1.4.1.1 trajectory (tests/data/witsml/README.md) -->
<trajectorys xmlns="http://www.witsml.org/schemas/1series" version="1.4.1.1">
  <trajectory uidWell="W-1" uidWellbore="W-1-B1" uid="T-1">
    <nameWell>Example 1</nameWell>
    <nameWellbore>Example 1 main bore</nameWellbore>
    <name>MWD run 3</name>
    <objectGrowing>false</objectGrowing>
    <mdMn uom="ft" datum="KB">0</mdMn>
    <mdMx uom="ft" datum="KB">3000</mdMx>
    <serviceCompany>Example Services</serviceCompany>
    <magDeclUsed uom="dega">-4.5</magDeclUsed>
    <aziRef>magnetic north</aziRef>
    <trajectoryStation uid="st-1">
      <dTimStn>2025-06-01T08:00:00Z</dTimStn>
      <typeTrajStation>tie in point</typeTrajStation>
      <md uom="ft" datum="KB">0</md>
      <tvd uom="ft" datum="KB">0</tvd>
      <incl uom="dega">0</incl>
      <azi uom="dega">0</azi>
      <iscwsaToolErrorModel>ISCWSA MWD Rev5</iscwsaToolErrorModel>
      <gravTotalFieldReference uom="m/s2">9.81</gravTotalFieldReference>
      <magTotalFieldReference uom="nT">50500</magTotalFieldReference>
      <magDipAngleReference uom="dega">72.1</magDipAngleReference>
      <magModelUsed>BGGM 2025</magModelUsed>
      <statusTrajStation>valid</statusTrajStation>
    </trajectoryStation>
    <trajectoryStation uid="st-2">
      <typeTrajStation>magnetic MWD</typeTrajStation>
      <md uom="ft" datum="KB">1000</md>
      <incl uom="dega">5.5</incl>
      <azi uom="dega">30.25</azi>
      <mtf uom="dega">12</mtf>
      <gtf uom="dega">300</gtf>
      <dls uom="dega/ft">0.0055</dls>
      <axialMagInterferenceCorUsed>true</axialMagInterferenceCorUsed>
      <gravTotalFieldReference uom="m/s2">9.81</gravTotalFieldReference>
      <magTotalFieldReference uom="nT">50500</magTotalFieldReference>
      <magDipAngleReference uom="dega">72.1</magDipAngleReference>
      <magModelUsed>BGGM 2025</magModelUsed>
      <rawData>
        <gravAxialRaw uom="m/s2">9.7648</gravAxialRaw>
        <gravTran1Raw uom="m/s2">-0.4701</gravTran1Raw>
        <gravTran2Raw uom="m/s2">0.8142</gravTran2Raw>
        <magAxialRaw uom="nT">48210</magAxialRaw>
        <magTran1Raw uom="nT">13050</magTran1Raw>
        <magTran2Raw uom="nT">-6120</magTran2Raw>
      </rawData>
      <corUsed>
        <magAxialDrlstrCor uom="nT">-312.5</magAxialDrlstrCor>
        <stnMagDeclUsed uom="dega">-4.5</stnMagDeclUsed>
      </corUsed>
      <valid>
        <magTotalFieldCalc uom="nT">50498</magTotalFieldCalc>
        <magDipAngleCalc uom="dega">72.05</magDipAngleCalc>
        <gravTotalFieldCalc uom="m/s2">9.8105</gravTotalFieldCalc>
      </valid>
      <matrixCov>
        <varianceNN uom="m2">0.1</varianceNN>
      </matrixCov>
      <commonData><comments>kept out</comments></commonData>
    </trajectoryStation>
    <trajectoryStation uid="st-3">
      <typeTrajStation>magnetic MWD</typeTrajStation>
      <md uom="ft">2000</md>
      <incl uom="dega">12.75</incl>
      <azi uom="dega">33.5</azi>
      <rawData>
        <gravAxialRaw uom="gn">0.975</gravAxialRaw>
        <gravTran1Raw uom="gn">-0.1</gravTran1Raw>
        <gravTran2Raw uom="gn">0.2</gravTran2Raw>
        <magAxialRaw uom="uT">47.5</magAxialRaw>
        <magTran1Raw uom="gauss">0.1512</magTran1Raw>
        <magTran2Raw uom="uT">-7.25</magTran2Raw>
      </rawData>
    </trajectoryStation>
    <trajectoryStation uid="st-4">
      <typeTrajStation>magnetic MWD</typeTrajStation>
      <md uom="ft">3000</md>
      <incl uom="dega">20</incl>
      <azi uom="dega">35</azi>
    </trajectoryStation>
    <commonData>
      <dTimCreation>2025-06-01T12:00:00Z</dTimCreation>
    </commonData>
  </trajectory>
</trajectorys>
