// OpenCASCADE alone, the reference time of the STEP reader (analysis/evaluate/evaluate_cad.cpp).
#include "peers.hpp"

#include <BRepMesh_IncrementalMesh.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <STEPControl_Reader.hxx>

#include <chrono>
#include <cmath>

namespace reuleaux::peers {

double occt_read_step_ms(const std::string& path, double deflection) {
  Message::DefaultMessenger()->ChangePrinters().Clear();
  const auto t0 = std::chrono::steady_clock::now();
  STEPControl_Reader r;
  if (r.ReadFile(path.c_str()) != IFSelect_RetDone || r.TransferRoots() == 0) return std::nan("");
  const TopoDS_Shape shape = r.OneShape();
  if (deflection > 0) BRepMesh_IncrementalMesh(shape, deflection, false, 0.25, false);
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace reuleaux::peers
