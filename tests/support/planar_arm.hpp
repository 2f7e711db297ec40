// Small robot descriptions written inline for tests, so a test states its own model.
#pragma once

#include <string>

namespace compliant::test {

// A planar arm in the x–z plane: two revolute joints about y, links of length l1, l2 with point-like
// masses m1, m2 at their ends (tiny inertia), tip frame at the end of link 2. Gravity along −z.
inline std::string planarTwoLinkUrdf(double l1, double l2, double m1, double m2) {
  auto mass = [](double m, double l) {
    return "<inertial><origin xyz=\"" + std::to_string(l) + " 0 0\"/><mass value=\"" + std::to_string(m) +
           "\"/><inertia ixx=\"1e-6\" iyy=\"1e-6\" izz=\"1e-6\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial>";
  };
  return "<robot name=\"planar\">"
         "<link name=\"base\"/>"
         "<link name=\"link1\">" +
         mass(m1, l1) +
         "</link>"
         "<link name=\"link2\">" +
         mass(m2, l2) +
         "</link>"
         "<link name=\"tip\"/>"
         "<joint name=\"j1\" type=\"revolute\"><parent link=\"base\"/><child link=\"link1\"/>"
         "<axis xyz=\"0 1 0\"/><limit lower=\"-3\" upper=\"3\" effort=\"50\" velocity=\"2\"/></joint>"
         "<joint name=\"j2\" type=\"revolute\"><parent link=\"link1\"/><child link=\"link2\"/>"
         "<origin xyz=\"" +
         std::to_string(l1) +
         " 0 0\"/>"
         "<axis xyz=\"0 1 0\"/><limit lower=\"-3\" upper=\"3\" effort=\"50\" velocity=\"2\"/></joint>"
         "<joint name=\"tip_joint\" type=\"fixed\"><parent link=\"link2\"/><child link=\"tip\"/>"
         "<origin xyz=\"" +
         std::to_string(l2) +
         " 0 0\"/></joint>"
         "</robot>";
}

// One continuous revolute joint about z carrying a 1 kg point mass at 0.1 m, and a prismatic joint.
inline std::string continuousAndPrismaticUrdf() {
  return "<robot name=\"cp\">"
         "<link name=\"base\"/>"
         "<link name=\"rotor\"><inertial><origin xyz=\"0.1 0 0\"/><mass value=\"1\"/>"
         "<inertia ixx=\"1e-4\" iyy=\"1e-4\" izz=\"1e-4\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link>"
         "<link name=\"slider\"><inertial><mass value=\"2\"/>"
         "<inertia ixx=\"1e-4\" iyy=\"1e-4\" izz=\"1e-4\" ixy=\"0\" ixz=\"0\" iyz=\"0\"/></inertial></link>"
         "<joint name=\"spin\" type=\"continuous\"><parent link=\"base\"/><child link=\"rotor\"/>"
         "<axis xyz=\"0 0 1\"/><limit effort=\"10\" velocity=\"3\"/></joint>"
         "<joint name=\"lift\" type=\"prismatic\"><parent link=\"rotor\"/><child link=\"slider\"/>"
         "<origin xyz=\"0.2 0 0\"/><axis xyz=\"0 0 1\"/><limit lower=\"0\" upper=\"0.5\" effort=\"100\" "
         "velocity=\"1\"/></joint>"
         "</robot>";
}

inline std::string repoPath(const std::string& relative) { return std::string(COMPLIANT_SOURCE_DIR) + "/" + relative; }

}  // namespace compliant::test
