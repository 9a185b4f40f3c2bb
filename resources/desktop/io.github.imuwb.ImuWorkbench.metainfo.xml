<?xml version="1.0" encoding="UTF-8"?>
<!-- AppStream metadata of IMU Workbench, checked by packaging/ci-package-check.sh. -->
<component type="desktop-application">
  <id>io.github.imuwb.ImuWorkbench</id>
  <metadata_license>CC0-1.0</metadata_license>
  <name>IMU Workbench</name>
  <summary>Characterise an inertial measurement unit</summary>
  <description>
    <p>
      IMU Workbench records a VectorNav VN-100 (or reads the recordings people already have:
      raw logs, serial captures, CSV, ROS 1 and ROS 2 bags, MATLAB files) and computes what a
      characterisation needs: statistics, the Allan family of deviations with confidence
      intervals, and the IEEE 952 noise terms compared with the datasheet.
    </p>
    <ul>
      <li>Live acquisition and crash-safe recording of every byte the sensor sends</li>
      <li>Allan deviation with chi-square intervals and fitted noise asymptotes</li>
      <li>Quantization, angle random walk, bias instability, rate random walk and rate ramp</li>
      <li>Vector PDF and self-contained HTML lab reports, also headless from the command line</li>
      <li>Kalibr, OpenVINS and VINS-Fusion noise models for visual-inertial estimators</li>
    </ul>
  </description>
  <launchable type="desktop-id">io.github.imuwb.ImuWorkbench.desktop</launchable>
  <developer_name>The IMU Workbench developers</developer_name>
  <url type="homepage">https://example.invalid/imu-workbench</url>
  <categories>
    <category>Science</category>
    <category>Engineering</category>
  </categories>
  <keywords>
    <keyword>IMU</keyword>
    <keyword>Allan deviation</keyword>
    <keyword>VectorNav</keyword>
  </keywords>
  <provides>
    <binary>imu-workbench</binary>
    <binary>imuwb</binary>
    <mediatype>application/x-imuwb-session</mediatype>
  </provides>
  <content_rating type="oars-1.1"/>
  <releases>
    <release version="0.1.0" date="2026-12-13">
      <description>
        <p>First release: acquisition, recording, analysis, reports and calibration outputs.</p>
      </description>
    </release>
  </releases>
</component>
