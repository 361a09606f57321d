<?xml version="1.0" encoding="UTF-8"?>
<testsuites name="wishbone targets" tests="7" failures="0" errors="0" skipped="0">
  <testsuite name="Road car front left (17 in) targets" tests="7" failures="0" errors="0" skipped="0">
    <properties>
      <property name="design" value="Road car front left (17 in)"/>
      <property name="file" value="designs/road-front.yaml"/>
      <property name="sha256" value="f60239ceea9801ecb91459413adf7ead649cd2001087f18431ecb74486e84abc"/>
      <property name="wishbone_version" value="0.1.0"/>
    </properties>
    <testcase name="camber_gain_deg_per_mm over design" classname="wishbone.road-front.design">
      <system-out>PASS: found -0.0079 deg/mm; required -0.0300 … -0.0050 deg/mm; worst -0.0079 deg/mm at design</system-out>
    </testcase>
    <testcase name="scrub_radius_mm over design" classname="wishbone.road-front.design">
      <system-out>PASS: found 40.55 mm; required -10.00 … 60.00 mm; worst 40.55 mm at design</system-out>
    </testcase>
    <testcase name="kpi_deg over design" classname="wishbone.road-front.design">
      <system-out>PASS: found 5.793 deg; required 5.000 … 15.000 deg; worst 5.793 deg at design</system-out>
    </testcase>
    <testcase name="toe_deg over travel" classname="wishbone.road-front.travel">
      <system-out>PASS: found 0.042 … 0.430 deg; required -0.500 … 0.500 deg; worst 0.430 deg at travel 80.00 mm, rack 0.00 mm</system-out>
    </testcase>
    <testcase name="motion_ratio over travel" classname="wishbone.road-front.travel">
      <system-out>PASS: found 0.7455 … 0.7725; required 0.7000 … 0.8500; worst 0.7455  at travel 80.00 mm, rack 0.00 mm</system-out>
    </testcase>
    <testcase name="max_pickup_force_n over loads" classname="wishbone.road-front.loads">
      <system-out>PASS: found 15827.6 N; required 0.0 … 18000.0 N; worst 15827.6 N in case bump</system-out>
    </testcase>
    <testcase name="damper_length_mm over travel" classname="wishbone.road-front.travel">
      <system-out>PASS: found 332.97 … 446.71 mm; required 300.00 … 480.00 mm; worst 332.97 mm at travel 80.00 mm, rack 0.00 mm</system-out>
    </testcase>
  </testsuite>
</testsuites>
