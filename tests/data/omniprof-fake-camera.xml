<?xml version="1.0" encoding="utf-8"?>
<!-- OmniProf test camera: the register map of Aravis's fake GigE Vision camera described
     with the SFNC features of a profilometer camera (Mono10/12 packed and unpacked,
     ExposureTime, Gain, DeviceTemperature, Line1 trigger, laser strobe lines, user outputs). -->
<RegisterDescription ModelName="OmniProfFake" VendorName="OmniProf" StandardNameSpace="None"
    SchemaMajorVersion="1" SchemaMinorVersion="0" SchemaSubMinorVersion="1"
    MajorVersion="1" MinorVersion="0" SubMinorVersion="0" ToolTip="OmniProf test camera"
    ProductGuid="0" VersionGuid="0" xmlns="http://www.genicam.org/GenApi/Version_1_0">
  <Category Name="Root" NameSpace="Standard">
    <pFeature>DeviceVendorName</pFeature>
    <pFeature>DeviceModelName</pFeature>
    <pFeature>DeviceID</pFeature>
    <pFeature>SensorWidth</pFeature>
    <pFeature>SensorHeight</pFeature>
    <pFeature>Width</pFeature>
    <pFeature>Height</pFeature>
    <pFeature>OffsetX</pFeature>
    <pFeature>OffsetY</pFeature>
    <pFeature>PixelFormat</pFeature>
    <pFeature>PayloadSize</pFeature>
    <pFeature>AcquisitionMode</pFeature>
    <pFeature>AcquisitionStart</pFeature>
    <pFeature>AcquisitionStop</pFeature>
    <pFeature>AcquisitionFrameRate</pFeature>
    <pFeature>TriggerSelector</pFeature>
    <pFeature>TriggerMode</pFeature>
    <pFeature>TriggerSource</pFeature>
    <pFeature>TriggerActivation</pFeature>
    <pFeature>TriggerSoftware</pFeature>
    <pFeature>ExposureTime</pFeature>
    <pFeature>Gain</pFeature>
    <pFeature>DeviceTemperature</pFeature>
    <pFeature>LineSelector</pFeature>
    <pFeature>LineMode</pFeature>
    <pFeature>LineSource</pFeature>
    <pFeature>UserOutputSelector</pFeature>
    <pFeature>UserOutputValue</pFeature>
  </Category>
  <StringReg Name="DeviceVendorName" NameSpace="Standard">
    <Address>0x48</Address>
    <Length>32</Length>
    <AccessMode>RO</AccessMode>
    <pPort>Device</pPort>
  </StringReg>
  <StringReg Name="DeviceModelName" NameSpace="Standard">
    <Address>0x68</Address>
    <Length>32</Length>
    <AccessMode>RO</AccessMode>
    <pPort>Device</pPort>
  </StringReg>
  <StringReg Name="DeviceID" NameSpace="Standard">
    <Address>0xd8</Address>
    <Length>16</Length>
    <AccessMode>RO</AccessMode>
    <pPort>Device</pPort>
  </StringReg>
  <Integer Name="SensorWidth" NameSpace="Standard">
    <pValue>SensorWidthReg</pValue>
    <Inc>1</Inc>
  </Integer>
  <IntReg Name="SensorWidthReg">
    <Address>0x11c</Address>
    <Length>4</Length>
    <AccessMode>RO</AccessMode>
    <pPort>Device</pPort>
    <Sign>Unsigned</Sign>
    <Endianess>BigEndian</Endianess>
  </IntReg>
  <Integer Name="SensorHeight" NameSpace="Standard">
    <pValue>SensorHeightReg</pValue>
    <Inc>1</Inc>
  </Integer>
  <IntReg Name="SensorHeightReg">
    <Address>0x118</Address>
    <Length>4</Length>
    <AccessMode>RO</AccessMode>
    <pPort>Device</pPort>
    <Sign>Unsigned</Sign>
    <Endianess>BigEndian</Endianess>
  </IntReg>
  <Integer Name="Width" NameSpace="Standard">
    <pValue>WidthReg</pValue>
    <Min>1</Min>
    <pMax>SensorWidth</pMax>
    <Inc>1</Inc>
  </Integer>
  <IntReg Name="WidthReg">
    <Address>0x100</Address>
    <Length>4</Length>
    <AccessMode>RW</AccessMode>
    <pPort>Device</pPort>
    <Sign>Unsigned</Sign>
    <Endianess>BigEndian</Endianess>
  </IntReg>
  <Integer Name="Height" NameSpace="Standard">
    <pValue>HeightReg</pValue>
    <Min>1</Min>
    <pMax>SensorHeight</pMax>
    <Inc>1</Inc>
  </Integer>
  <IntReg Name="HeightReg">
    <Address>0x104</Address>
    <Length>4</Length>
    <AccessMode>RW</AccessMode>
    <pPort>Device</pPort>
    <Sign>Unsigned</Sign>
    <Endianess>BigEndian</Endianess>
  </IntReg>
  <Integer Name="OffsetX" NameSpace="Standard">
    <pValue>OffsetXReg</pValue>
    <Min>0</Min>
    <pMax>SensorWidth</pMax>
    <Inc>1</Inc>
  </Integer>
  <IntReg Name="OffsetXReg">
    <Address>0x130</Address>
    <Length>4</Length>
    <AccessMode>RW</AccessMode>
    <pPort>Device</pPort>
    <Sign>Unsigned</Sign>
    <Endianess>BigEndian</Endianess>
  </IntReg>
  <Integer Name="OffsetY" NameSpace="Standard">
    <pValue>OffsetYReg</pValue>
    <Min>0</Min>
    <pMax>SensorHeight</pMax>
    <Inc>1</Inc>
  </Integer>
  <IntReg Name="OffsetYReg">
    <Address>0x134</Address>
    <Length>4</Length>
    <AccessMode>RW</AccessMode>
    <pPort>Device</pPort>
    <Sign>Unsigned</Sign>
    <Endianess>BigEndian</Endianess>
  </IntReg>
  <Enumeration Name="PixelFormat" NameSpace="Standard">
    <EnumEntry Name="Mono8" NameSpace="Standard"><Value>17301505</Value></EnumEntry>
    <EnumEntry Name="Mono10" NameSpace="Standard"><Value>17825795</Value></EnumEntry>
    <EnumEntry Name="Mono10Packed" NameSpace="Standard"><Value>17563652</Value></EnumEntry>
    <EnumEntry Name="Mono12" NameSpace="Standard"><Value>17825797</Value></EnumEntry>
    <EnumEntry Name="Mono12Packed" NameSpace="Standard"><Value>17563654</Value></EnumEntry>
    <EnumEntry Name="Mono16" NameSpace="Standard"><Value>17825799</Value></EnumEntry>
    <EnumEntry Name="Mono10p" NameSpace="Standard"><Value>17432646</Value></EnumEntry>
    <EnumEntry Name="Mono12p" NameSpace="Standard"><Value>17563719</Value></EnumEntry>
    <pValue>PixelFormatReg</pValue>
  </Enumeration>
  <IntReg Name="PixelFormatReg">
    <Address>0x128</Address>
    <Length>4</Length>
    <AccessMode>RW</AccessMode>
    <pPort>Device</pPort>
    <Sign>Unsigned</Sign>
    <Endianess>BigEndian</Endianess>
  </IntReg>
  <IntSwissKnife Name="PayloadSize" NameSpace="Standard">
    <pVariable Name="W">Width</pVariable>
    <pVariable Name="H">Height</pVariable>
    <pVariable Name="PF">PixelFormat</pVariable>
    <Formula>W * H * ((PF &gt;&gt; 16) &amp; 0xFF) / 8</Formula>
  </IntSwissKnife>
  <Enumeration Name="AcquisitionMode" NameSpace="Standard">
    <EnumEntry Name="Continuous" NameSpace="Standard"><Value>1</Value></EnumEntry>
    <EnumEntry Name="SingleFrame" NameSpace="Standard"><Value>2</Value></EnumEntry>
    <pValue>AcquisitionModeReg</pValue>
  </Enumeration>
  <IntReg Name="AcquisitionModeReg">
    <Address>0x12c</Address>
    <Length>4</Length>
    <AccessMode>RW</AccessMode>
    <pPort>Device</pPort>
    <Sign>Unsigned</Sign>
    <Endianess>BigEndian</Endianess>
  </IntReg>
  <Command Name="AcquisitionStart" NameSpace="Standard">
    <pValue>AcquisitionReg</pValue>
    <CommandValue>1</CommandValue>
  </Command>
  <Command Name="AcquisitionStop" NameSpace="Standard">
    <pValue>AcquisitionReg</pValue>
    <CommandValue>0</CommandValue>
  </Command>
  <IntReg Name="AcquisitionReg">
    <Address>0x124</Address>
    <Length>4</Length>
    <AccessMode>WO</AccessMode>
    <pPort>Device</pPort>
    <Sign>Unsigned</Sign>
    <Endianess>BigEndian</Endianess>
  </IntReg>
  <Float Name="AcquisitionFrameRate" NameSpace="Standard">
    <pValue>AcquisitionFrameRateConverter</pValue>
    <Min>0.1</Min>
    <Max>1000.0</Max>
  </Float>
  <Converter Name="AcquisitionFrameRateConverter">
    <FormulaTo>(1000000 / FROM)</FormulaTo>
    <FormulaFrom>(1000000 / TO)</FormulaFrom>
    <pValue>FramePeriodUs</pValue>
  </Converter>
  <Integer Name="FramePeriodUs" NameSpace="Standard">
    <pValue>FramePeriodReg</pValue>
    <Min>1000</Min>
    <Max>10000000</Max>
    <Inc>1</Inc>
  </Integer>
  <IntReg Name="FramePeriodReg">
    <Address>0x138</Address>
    <Length>4</Length>
    <AccessMode>RW</AccessMode>
    <pPort>Device</pPort>
    <Sign>Unsigned</Sign>
    <Endianess>BigEndian</Endianess>
  </IntReg>
  <Enumeration Name="TriggerSelector" NameSpace="Standard">
    <EnumEntry Name="FrameStart" NameSpace="Standard"><Value>0</Value></EnumEntry>
    <pValue>TriggerSelectorValue</pValue>
  </Enumeration>
  <Integer Name="TriggerSelectorValue">
    <Value>0</Value>
  </Integer>
  <Enumeration Name="TriggerMode" NameSpace="Standard">
    <EnumEntry Name="Off" NameSpace="Standard"><Value>0</Value></EnumEntry>
    <EnumEntry Name="On" NameSpace="Standard"><Value>1</Value></EnumEntry>
    <pValue>TriggerModeReg</pValue>
  </Enumeration>
  <IntReg Name="TriggerModeReg">
    <Address>0x300</Address>
    <pIndex Offset="0x20">TriggerSelectorValue</pIndex>
    <Length>4</Length>
    <AccessMode>RW</AccessMode>
    <pPort>Device</pPort>
    <Sign>Unsigned</Sign>
    <Endianess>BigEndian</Endianess>
  </IntReg>
  <Enumeration Name="TriggerSource" NameSpace="Standard">
    <EnumEntry Name="Line0" NameSpace="Standard"><Value>0</Value></EnumEntry>
    <EnumEntry Name="Software" NameSpace="Standard"><Value>1</Value></EnumEntry>
    <EnumEntry Name="Line1" NameSpace="Standard"><Value>2</Value></EnumEntry>
    <pValue>TriggerSourceReg</pValue>
  </Enumeration>
  <IntReg Name="TriggerSourceReg">
    <Address>0x304</Address>
    <pIndex Offset="0x20">TriggerSelectorValue</pIndex>
    <Length>4</Length>
    <AccessMode>RW</AccessMode>
    <pPort>Device</pPort>
    <Sign>Unsigned</Sign>
    <Endianess>BigEndian</Endianess>
  </IntReg>
  <Enumeration Name="TriggerActivation" NameSpace="Standard">
    <EnumEntry Name="RisingEdge" NameSpace="Standard"><Value>0</Value></EnumEntry>
    <EnumEntry Name="FallingEdge" NameSpace="Standard"><Value>1</Value></EnumEntry>
    <pValue>TriggerActivationReg</pValue>
  </Enumeration>
  <IntReg Name="TriggerActivationReg">
    <Address>0x308</Address>
    <pIndex Offset="0x20">TriggerSelectorValue</pIndex>
    <Length>4</Length>
    <AccessMode>RW</AccessMode>
    <pPort>Device</pPort>
    <Sign>Unsigned</Sign>
    <Endianess>BigEndian</Endianess>
  </IntReg>
  <Command Name="TriggerSoftware" NameSpace="Standard">
    <pValue>TriggerSoftwareReg</pValue>
    <CommandValue>1</CommandValue>
  </Command>
  <IntReg Name="TriggerSoftwareReg">
    <Address>0x30c</Address>
    <Length>4</Length>
    <AccessMode>WO</AccessMode>
    <pPort>Device</pPort>
    <Sign>Unsigned</Sign>
    <Endianess>BigEndian</Endianess>
  </IntReg>
  <Float Name="ExposureTime" NameSpace="Standard">
    <pValue>ExposureTimeConverter</pValue>
    <Min>10.0</Min>
    <Max>1000000.0</Max>
  </Float>
  <Converter Name="ExposureTimeConverter">
    <FormulaTo>FROM</FormulaTo>
    <FormulaFrom>TO</FormulaFrom>
    <pValue>ExposureReg</pValue>
  </Converter>
  <IntReg Name="ExposureReg">
    <Address>0x120</Address>
    <Length>4</Length>
    <AccessMode>RW</AccessMode>
    <pPort>Device</pPort>
    <Sign>Unsigned</Sign>
    <Endianess>BigEndian</Endianess>
  </IntReg>
  <Float Name="Gain" NameSpace="Standard">
    <pValue>GainConverter</pValue>
    <Min>0.0</Min>
    <Max>24.0</Max>
  </Float>
  <Converter Name="GainConverter">
    <FormulaTo>FROM</FormulaTo>
    <FormulaFrom>TO</FormulaFrom>
    <pValue>GainReg</pValue>
  </Converter>
  <IntReg Name="GainReg">
    <Address>0x110</Address>
    <Length>4</Length>
    <AccessMode>RW</AccessMode>
    <pPort>Device</pPort>
    <Sign>Unsigned</Sign>
    <Endianess>BigEndian</Endianess>
  </IntReg>
  <!-- A constant, so tests can see the temperature reach the capture report and the live view. -->
  <Float Name="DeviceTemperature" NameSpace="Standard">
    <Value>41.5</Value>
    <Min>-40.0</Min>
    <Max>125.0</Max>
    <Unit>C</Unit>
  </Float>
  <Enumeration Name="LineSelector" NameSpace="Standard">
    <EnumEntry Name="Line1" NameSpace="Standard"><Value>1</Value></EnumEntry>
    <EnumEntry Name="Line2" NameSpace="Standard"><Value>2</Value></EnumEntry>
    <pValue>LineSelectorValue</pValue>
  </Enumeration>
  <Integer Name="LineSelectorValue">
    <Value>0</Value>
  </Integer>
  <Enumeration Name="LineMode" NameSpace="Standard">
    <EnumEntry Name="Input" NameSpace="Standard"><Value>0</Value></EnumEntry>
    <EnumEntry Name="Output" NameSpace="Standard"><Value>1</Value></EnumEntry>
    <pValue>LineModeReg</pValue>
  </Enumeration>
  <IntReg Name="LineModeReg">
    <Address>0x400</Address>
    <pIndex Offset="0x4">LineSelectorValue</pIndex>
    <Length>4</Length>
    <AccessMode>RW</AccessMode>
    <pPort>Device</pPort>
    <Sign>Unsigned</Sign>
    <Endianess>BigEndian</Endianess>
  </IntReg>
  <Enumeration Name="LineSource" NameSpace="Standard">
    <EnumEntry Name="Off" NameSpace="Standard"><Value>0</Value></EnumEntry>
    <EnumEntry Name="ExposureActive" NameSpace="Standard"><Value>1</Value></EnumEntry>
    <EnumEntry Name="UserOutput0" NameSpace="Standard"><Value>2</Value></EnumEntry>
    <EnumEntry Name="UserOutput1" NameSpace="Standard"><Value>3</Value></EnumEntry>
    <pValue>LineSourceReg</pValue>
  </Enumeration>
  <IntReg Name="LineSourceReg">
    <Address>0x420</Address>
    <pIndex Offset="0x4">LineSelectorValue</pIndex>
    <Length>4</Length>
    <AccessMode>RW</AccessMode>
    <pPort>Device</pPort>
    <Sign>Unsigned</Sign>
    <Endianess>BigEndian</Endianess>
  </IntReg>
  <Enumeration Name="UserOutputSelector" NameSpace="Standard">
    <EnumEntry Name="UserOutput0" NameSpace="Standard"><Value>0</Value></EnumEntry>
    <EnumEntry Name="UserOutput1" NameSpace="Standard"><Value>1</Value></EnumEntry>
    <pValue>UserOutputSelectorValue</pValue>
  </Enumeration>
  <Integer Name="UserOutputSelectorValue">
    <Value>0</Value>
  </Integer>
  <Boolean Name="UserOutputValue" NameSpace="Standard">
    <pValue>UserOutputValueReg</pValue>
    <OnValue>1</OnValue>
    <OffValue>0</OffValue>
  </Boolean>
  <IntReg Name="UserOutputValueReg">
    <Address>0x440</Address>
    <pIndex Offset="0x4">UserOutputSelectorValue</pIndex>
    <Length>4</Length>
    <AccessMode>RW</AccessMode>
    <pPort>Device</pPort>
    <Sign>Unsigned</Sign>
    <Endianess>BigEndian</Endianess>
  </IntReg>
  <Port Name="Device" NameSpace="Standard"/>
</RegisterDescription>
