// sim_node as a process; its body, parameters and topics: sim_node.cpp (also a nodelet).
#include "node_bodies.h"
#include "node_params.h"

int main(int argc, char** argv) {
  using namespace mvpc::ros_adapters;
  return runNode(argc, argv, "sim_node", makeSimNode);
}
