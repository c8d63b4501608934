<?xml version="1.0"?>
<robot name="random_tree">
  <link name="l0">
    <inertial>
      <origin xyz="-0.0611 0.0287 0.0007" rpy="0 0 0"/>
      <mass value="0.3313"/>
      <inertia ixx="0.001322372892" ixy="6.62862977e-05" ixz="-1.956352598e-05" iyy="0.0003659963334" iyz="0.0002376429843" izz="0.001267078519"/>
    </inertial>
  </link>
  <link name="l1">
    <inertial>
      <origin xyz="-0.0453 0.0335 -0.0855" rpy="0 0 0"/>
      <mass value="2.355"/>
      <inertia ixx="0.01870701944" ixy="0.00494453804" ixz="0.001853089555" iyy="0.01947784023" iyz="-0.0006253217874" izz="0.01414965672"/>
    </inertial>
  </link>
  <link name="l2">
    <inertial>
      <origin xyz="0.0462 -0.0999 0.099" rpy="0 0 0"/>
      <mass value="1.4036"/>
      <inertia ixx="0.01380550179" ixy="0.0005470549102" ixz="0.001115475216" iyy="0.01529030251" iyz="0.0009589824053" izz="0.0112379744"/>
    </inertial>
  </link>
  <link name="l3">
    <inertial>
      <origin xyz="0.0198 0.0613 -0.0407" rpy="0 0 0"/>
      <mass value="1.0671"/>
      <inertia ixx="0.008983743966" ixy="6.63498231e-05" ixz="-0.001513945191" iyy="0.008443787777" iyz="-0.001491601014" izz="0.002607318603"/>
    </inertial>
  </link>
  <link name="l4">
    <inertial>
      <origin xyz="0.0269 -0.0437 0.0422" rpy="0 0 0"/>
      <mass value="0.4874"/>
      <inertia ixx="0.007397409517" ixy="0.0001334371933" ixz="-0.0001871502286" iyy="0.006654071931" iyz="0.001108029164" izz="0.004155646554"/>
    </inertial>
  </link>
  <link name="l5">
    <inertial>
      <origin xyz="0.0362 -0.0653 -0.0249" rpy="0 0 0"/>
      <mass value="1.9476"/>
      <inertia ixx="0.02593341442" ixy="-0.003479712273" ixz="-0.002347024208" iyy="0.0335013532" iyz="0.001071703925" izz="0.0188692628"/>
    </inertial>
  </link>
  <link name="l6">
    <inertial>
      <origin xyz="0.0264 0.0107 -0.0105" rpy="0 0 0"/>
      <mass value="1.9855"/>
      <inertia ixx="0.01392719206" ixy="0.001007879641" ixz="-7.286401863e-05" iyy="0.002213380728" iyz="0.0004175922623" izz="0.01385109941"/>
    </inertial>
  </link>
  <link name="l7">
    <inertial>
      <origin xyz="0.0706 0.047 -0.0521" rpy="0 0 0"/>
      <mass value="0.7705"/>
      <inertia ixx="0.00282317395" ixy="-4.03001119e-05" ixz="-0.0004153199433" iyy="0.003155681175" iyz="0.0004964435352" izz="0.001154623645"/>
    </inertial>
  </link>
  <link name="l8">
    <inertial>
      <origin xyz="0.0709 0.041 0.095" rpy="0 0 0"/>
      <mass value="2.0744"/>
      <inertia ixx="0.01515936674" ixy="0.002676062368" ixz="0.0004043578513" iyy="0.006316164313" iyz="0.002555061108" izz="0.01446379676"/>
    </inertial>
  </link>
  <link name="l9">
    <inertial>
      <origin xyz="-0.0683 -0.0618 -0.0831" rpy="0 0 0"/>
      <mass value="2.6261"/>
      <inertia ixx="0.03019943911" ixy="-0.000227604626" ixz="0.008479956525" iyy="0.04771440105" iyz="0.0007548474983" izz="0.02132500208"/>
    </inertial>
  </link>
  <link name="l10">
    <inertial>
      <origin xyz="-0.0457 0.0661 -0.0248" rpy="0 0 0"/>
      <mass value="1.2603"/>
      <inertia ixx="0.001486811642" ixy="-6.366988894e-05" ixz="-0.0005112762116" iyy="0.002164201023" iyz="-4.52498837e-05" izz="0.001788743881"/>
    </inertial>
  </link>
  <link name="l11">
    <inertial>
      <origin xyz="0.0543 0.0628 0.059" rpy="0 0 0"/>
      <mass value="2.0185"/>
      <inertia ixx="0.01882233693" ixy="0.001230625404" ixz="-0.00127069237" iyy="0.02287158025" iyz="-0.002881900873" izz="0.01246217125"/>
    </inertial>
  </link>
  <link name="l12">
    <inertial>
      <origin xyz="-0.0926 0.0554 -0.0751" rpy="0 0 0"/>
      <mass value="2.7964"/>
      <inertia ixx="0.03318286343" ixy="0.001872860654" ixz="-0.000444115677" iyy="0.01499027512" iyz="0.0005952812957" izz="0.02949198105"/>
    </inertial>
  </link>
  <link name="l13">
    <inertial>
      <origin xyz="0.0826 0.0845 0.0747" rpy="0 0 0"/>
      <mass value="0.3796"/>
      <inertia ixx="0.001773226527" ixy="-0.0001746007358" ixz="0.0005570458978" iyy="0.001700390644" iyz="-0.0003332563073" izz="0.001941093539"/>
    </inertial>
  </link>
  <link name="l14">
    <inertial>
      <origin xyz="-0.0629 0.0861 0.0242" rpy="0 0 0"/>
      <mass value="2.9441"/>
      <inertia ixx="0.007146601524" ixy="-0.0007432008641" ixz="-0.001974898511" iyy="0.01652835338" iyz="-0.0001338253534" izz="0.01843029285"/>
    </inertial>
  </link>
  <link name="l15">
    <inertial>
      <origin xyz="0.0089 0.0487 0.0611" rpy="0 0 0"/>
      <mass value="1.8711"/>
      <inertia ixx="0.03084305572" ixy="0.01149198718" ixz="-0.002123708538" iyy="0.02790023589" iyz="-0.002786690691" izz="0.02567523871"/>
    </inertial>
  </link>
  <link name="l16">
    <inertial>
      <origin xyz="0.0035 0.0329 0.0056" rpy="0 0 0"/>
      <mass value="2.9346"/>
      <inertia ixx="0.02810584794" ixy="-0.0009391284296" ixz="0.0002841712241" iyy="0.03398301409" iyz="-0.0006949770797" izz="0.0280674804"/>
    </inertial>
  </link>
  <joint name="z_trunk" type="revolute">
    <parent link="l0"/>
    <child link="l1"/>
    <origin xyz="0.27 0.1139 -0.1984" rpy="1.4838 -1.0859 -2.4663"/>
    <axis xyz="-0.787953 0.514933 0.337601"/>
    <limit effort="10" velocity="1" lower="-3" upper="3"/>
  </joint>
  <joint name="m_a2" type="revolute">
    <parent link="l1"/>
    <child link="l2"/>
    <origin xyz="0.0545 0.1928 0.268" rpy="-2.2836 -0.795 0.1467"/>
    <axis xyz="-0.828078 -0.496147 -0.261006"/>
    <limit effort="10" velocity="1" lower="-3" upper="3"/>
  </joint>
  <joint name="fixed_a3" type="fixed">
    <parent link="l2"/>
    <child link="l3"/>
    <origin xyz="-0.1976 0.0533 0.0455" rpy="-2.4918 1.919 2.682"/>
  </joint>
  <joint name="b_leg" type="prismatic">
    <parent link="l0"/>
    <child link="l4"/>
    <origin xyz="0.2508 -0.2255 -0.0205" rpy="-2.5481 -0.0759 0.9448"/>
    <axis xyz="-0.806219 0.193428 0.559103"/>
    <limit effort="10" velocity="1" lower="-3" upper="3"/>
  </joint>
  <joint name="k_b2" type="revolute">
    <parent link="l4"/>
    <child link="l5"/>
    <origin xyz="-0.0831 0.1817 -0.0743" rpy="0.8158 -0.0555 -1.1801"/>
    <axis xyz="-0.834267 -0.465132 -0.29606"/>
    <limit effort="10" velocity="1" lower="-3" upper="3"/>
  </joint>
  <joint name="c_b3" type="revolute">
    <parent link="l5"/>
    <child link="l6"/>
    <origin xyz="0.2722 0.242 -0.0182" rpy="-1.0621 -2.8894 1.5495"/>
    <axis xyz="0.14238 -0.665666 -0.732541"/>
    <limit effort="10" velocity="1" lower="-3" upper="3"/>
  </joint>
  <joint name="a_b4" type="revolute">
    <parent link="l4"/>
    <child link="l7"/>
    <origin xyz="0.0379 0.0911 0.0301" rpy="-0.1921 0.3996 -2.9933"/>
    <axis xyz="0.210237 -0.53769 -0.816511"/>
    <limit effort="10" velocity="1" lower="-3" upper="3"/>
  </joint>
  <joint name="p_b5" type="prismatic">
    <parent link="l7"/>
    <child link="l8"/>
    <origin xyz="-0.1933 0.1969 -0.1423" rpy="-2.5857 -0.7375 0.7973"/>
    <axis xyz="-0.198789 0.344277 0.917582"/>
    <limit effort="10" velocity="1" lower="-3" upper="3"/>
  </joint>
  <joint name="y_arm" type="revolute">
    <parent link="l0"/>
    <child link="l9"/>
    <origin xyz="-0.2935 0.1384 -0.0507" rpy="0.2589 -0.0153 -0.6579"/>
    <axis xyz="-0.873596 0.225852 0.431069"/>
    <limit effort="10" velocity="1" lower="-3" upper="3"/>
  </joint>
  <joint name="fixed_y2" type="fixed">
    <parent link="l9"/>
    <child link="l10"/>
    <origin xyz="0.0825 -0.1113 0.1892" rpy="1.9778 2.4641 -3.1084"/>
  </joint>
  <joint name="w_y3" type="revolute">
    <parent link="l10"/>
    <child link="l11"/>
    <origin xyz="0.2849 -0.0228 0.1174" rpy="2.9589 0.7079 -1.875"/>
    <axis xyz="-0.230316 -0.869429 -0.437091"/>
    <limit effort="10" velocity="1" lower="-3" upper="3"/>
  </joint>
  <joint name="d_y4" type="revolute">
    <parent link="l10"/>
    <child link="l12"/>
    <origin xyz="0.0403 -0.1277 -0.1236" rpy="2.2695 2.3715 1.1122"/>
    <axis xyz="-0.749908 -0.296145 0.591554"/>
    <limit effort="10" velocity="1" lower="-3" upper="3"/>
  </joint>
  <joint name="e_y5" type="revolute">
    <parent link="l12"/>
    <child link="l13"/>
    <origin xyz="0.05 -0.2897 0.2314" rpy="1.9732 -1.0862 2.1446"/>
    <axis xyz="-0.498577 -0.552765 -0.667737"/>
    <limit effort="10" velocity="1" lower="-3" upper="3"/>
  </joint>
  <joint name="n_a4" type="revolute">
    <parent link="l3"/>
    <child link="l14"/>
    <origin xyz="0.208 0.0236 0.2103" rpy="-0.838 0.6211 -3.1269"/>
    <axis xyz="-0.381021 0.770627 0.51084"/>
    <limit effort="10" velocity="1" lower="-3" upper="3"/>
  </joint>
  <joint name="s_y6" type="prismatic">
    <parent link="l13"/>
    <child link="l15"/>
    <origin xyz="0.2136 0.1254 0.017" rpy="2.7241 2.9687 1.6729"/>
    <axis xyz="-0.471612 -0.87825 0.079115"/>
    <limit effort="10" velocity="1" lower="-3" upper="3"/>
  </joint>
  <joint name="q_b6" type="revolute">
    <parent link="l8"/>
    <child link="l16"/>
    <origin xyz="-0.0982 0.1522 -0.1657" rpy="2.3192 2.9153 2.0952"/>
    <axis xyz="-0.744911 -0.666052 -0.038497"/>
    <limit effort="10" velocity="1" lower="-3" upper="3"/>
  </joint>
</robot>
