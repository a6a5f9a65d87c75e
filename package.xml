<?xml version="1.0"?>
<package format="3">
  <name>pcl_decoration</name>
  <version>0.1.0</version>
  <description>
    Segmentation of decoration (bracelets, chains, cords, beads, ornamental bands) from the smooth
    body of scanned statue limbs, as PCL-compatible filter, feature and segmentation classes.
  </description>
  <maintainer email="dev@pcl-decoration.invalid">pcl_decoration developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>cmake</buildtool_depend>

  <depend>libpcl-all-dev</depend>
  <depend>boost</depend>
  <depend>eigen</depend>
  <test_depend>gtest</test_depend>

  <export>
    <build_type>cmake</build_type>
  </export>
</package>
