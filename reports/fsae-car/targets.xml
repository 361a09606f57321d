<?xml version="1.0" encoding="UTF-8"?>
<testsuites name="wishbone targets" tests="15" failures="0" errors="0" skipped="0">
  <testsuite name="Sample FSAE car car targets" tests="4" failures="0" errors="0" skipped="0">
    <properties>
      <property name="car" value="Sample FSAE car"/>
      <property name="file" value="designs/fsae-car.yaml"/>
      <property name="sha256" value="cc802fa271b06fe29fdb8c88f7b095d8f742db2d460ee4488e464fd8feea47f3"/>
      <property name="wishbone_version" value="0.1.0"/>
    </properties>
    <testcase name="roll_gradient_deg_per_g (car)" classname="wishbone.car.car">
      <system-out>roll_gradient_deg_per_g (car) 0.558324 deg/g in [0.3, 0.6]: met</system-out>
    </testcase>
    <testcase name="lltd_front_pct (car)" classname="wishbone.car.car">
      <system-out>lltd_front_pct (car) 54.2004 % in [50, 55]: met</system-out>
    </testcase>
    <testcase name="ride_frequency_hz (front)" classname="wishbone.car.front">
      <system-out>ride_frequency_hz (front) 2.93243 Hz in [2.5, 3.5]: met</system-out>
    </testcase>
    <testcase name="ride_frequency_hz (rear)" classname="wishbone.car.rear">
      <system-out>ride_frequency_hz (rear) 3.31724 Hz in [2.5, 3.5]: met</system-out>
    </testcase>
  </testsuite>
  <testsuite name="Sample FSAE front left targets" tests="7" failures="0" errors="0" skipped="0">
    <properties>
      <property name="design" value="Sample FSAE front left"/>
      <property name="file" value="designs/fsae-front.yaml"/>
      <property name="sha256" value="31e07d234815a76ccda9b144d5a9db4f5aaeae447c92be2dcdd80429f5a97408"/>
      <property name="wishbone_version" value="0.1.0"/>
    </properties>
    <testcase name="camber_gain_deg_per_mm over design" classname="wishbone.fsae-front.design">
      <system-out>PASS: found -0.0263 deg/mm; required -0.0400 … -0.0100 deg/mm; worst -0.0263 deg/mm at design</system-out>
    </testcase>
    <testcase name="scrub_radius_mm over design" classname="wishbone.fsae-front.design">
      <system-out>PASS: found 30.07 mm; required 0.00 … 40.00 mm; worst 30.07 mm at design</system-out>
    </testcase>
    <testcase name="toe_deg over travel" classname="wishbone.fsae-front.travel">
      <system-out>PASS: found -0.024 … 0.000 deg; required -0.100 … 0.100 deg; worst -0.024 deg at travel 30.00 mm, rack 0.00 mm</system-out>
    </testcase>
    <testcase name="max_member_force_n over loads" classname="wishbone.fsae-front.loads">
      <system-out>PASS: found 5314.4 N; required 0.0 … 6000.0 N; worst 5314.4 N in case braking</system-out>
    </testcase>
    <testcase name="wheel_clearance_mm over surface" classname="wishbone.fsae-front.surface">
      <system-out>PASS: found 19.00 … 37.16 mm; required 5.00 … 1000.00 mm; worst 19.00 mm at travel 30.00 mm, rack -30.00 mm</system-out>
    </testcase>
    <testcase name="link_clearance_mm over surface" classname="wishbone.fsae-front.surface">
      <system-out>PASS: found 7.01 … 12.63 mm; required 3.00 … 1000.00 mm; worst 7.01 mm at travel -30.00 mm, rack -30.00 mm</system-out>
    </testcase>
    <testcase name="damper_length_mm over travel" classname="wishbone.fsae-front.travel">
      <system-out>PASS: found 178.51 … 231.34 mm; required 170.00 … 240.00 mm; worst 178.51 mm at travel 30.00 mm, rack 0.00 mm</system-out>
    </testcase>
  </testsuite>
  <testsuite name="Sample FSAE rear left targets" tests="4" failures="0" errors="0" skipped="0">
    <properties>
      <property name="design" value="Sample FSAE rear left"/>
      <property name="file" value="designs/fsae-rear.yaml"/>
      <property name="sha256" value="98d9b721a7ea76b2e2928502591a98aef8933a90ca1881983b34e0a3976c5cc8"/>
      <property name="wishbone_version" value="0.1.0"/>
    </properties>
    <testcase name="camber_gain_deg_per_mm over design" classname="wishbone.fsae-rear.design">
      <system-out>PASS: found -0.0324 deg/mm; required -0.0400 … -0.0100 deg/mm; worst -0.0324 deg/mm at design</system-out>
    </testcase>
    <testcase name="toe_deg over travel" classname="wishbone.fsae-rear.travel">
      <system-out>PASS: found 0.099 … 0.212 deg; required 0.000 … 0.400 deg; worst 0.099 deg at travel -30.00 mm, rack 0.00 mm</system-out>
    </testcase>
    <testcase name="anti_squat_pct over design" classname="wishbone.fsae-rear.design">
      <system-out>PASS: found 26.9 %; required 0.0 … 40.0 %; worst 26.9 % at design</system-out>
    </testcase>
    <testcase name="damper_length_mm over travel" classname="wishbone.fsae-rear.travel">
      <system-out>PASS: found 178.62 … 231.14 mm; required 170.00 … 240.00 mm; worst 178.62 mm at travel 30.00 mm, rack 0.00 mm</system-out>
    </testcase>
  </testsuite>
</testsuites>
