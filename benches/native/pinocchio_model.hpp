// The chain as benches/native.py exports it (export_pinocchio), read back into a pin::Model: one
// line "joint PARENT TYPE ax ay az R(9) p(3) mass cx cy cz Ixx Ixy Ixz Iyy Iyz Izz" per joint,
// then "tip PARENT R(9) p(3)". Shared by pinocchio_bench.cpp and pinocchio_codegen.cpp; include it
// after any Pinocchio scalar-support header (the code-generation one must come first).
#pragma once

#include <pinocchio/multibody.hpp>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>

namespace pin = pinocchio;

static pin::SE3 read_se3(std::istream& in) {
  Eigen::Matrix3d R;
  Eigen::Vector3d p;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) in >> R(r, c);
  in >> p[0] >> p[1] >> p[2];
  return pin::SE3(R, p);
}

static pin::Model read_model(const std::string& path, pin::FrameIndex& tip) {
  std::ifstream file(path);
  pin::Model model;
  std::string line;
  while (std::getline(file, line)) {
    std::istringstream in(line);
    std::string kind;
    in >> kind;
    if (kind == "joint") {
      int parent;
      std::string type;
      Eigen::Vector3d axis;
      in >> parent >> type >> axis[0] >> axis[1] >> axis[2];
      pin::SE3 placement = read_se3(in);
      double mass;
      Eigen::Vector3d com;
      double ixx, ixy, ixz, iyy, iyz, izz;
      in >> mass >> com[0] >> com[1] >> com[2] >> ixx >> ixy >> ixz >> iyy >> iyz >> izz;
      const std::string name = "j" + std::to_string(model.njoints);
      pin::JointIndex id;
      if (type == "RX") id = model.addJoint(parent, pin::JointModelRX(), placement, name);
      else if (type == "RY") id = model.addJoint(parent, pin::JointModelRY(), placement, name);
      else if (type == "RZ") id = model.addJoint(parent, pin::JointModelRZ(), placement, name);
      else if (type == "PX") id = model.addJoint(parent, pin::JointModelPX(), placement, name);
      else if (type == "PY") id = model.addJoint(parent, pin::JointModelPY(), placement, name);
      else if (type == "PZ") id = model.addJoint(parent, pin::JointModelPZ(), placement, name);
      else if (type == "R") id = model.addJoint(parent, pin::JointModelRevoluteUnaligned(axis), placement, name);
      else if (type == "P") id = model.addJoint(parent, pin::JointModelPrismaticUnaligned(axis), placement, name);
      else {
        std::fprintf(stderr, "unknown joint type %s\n", type.c_str());
        std::exit(2);
      }
      Eigen::Matrix3d I;
      I << ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz;
      model.appendBodyToJoint(id, pin::Inertia(mass, com, I), pin::SE3::Identity());
    } else if (kind == "tip") {
      int parent;
      in >> parent;
      tip = model.addFrame(pin::Frame("tip", parent, read_se3(in), pin::OP_FRAME));
    }
  }
  return model;
}
