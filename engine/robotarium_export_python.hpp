#pragma once
// The numpy transcriptions `hybridnav export robotarium` writes into main.py beside the hybrid
// controller's (engine/robotarium_export.cpp): the local barrier, ORCA and the barrier
// certificates' QP and pipelines. Each keeps the C++ code's order of operations, so that the
// exported controller computes hybridnav's numbers to the last bit or nearly.

namespace hybridnav::engine::export_python {

/// Python: controller.barrier: local: controller/local_barrier.* and the local branches of navigation_field.cpp.
extern const char* const kLocalBarrierPython;
/// Python: the baselines' nominal and unicycle map (controller/baseline_controllers.cpp).
extern const char* const kBaselinePython;
/// Python: controller.type orca (controller/orca.cpp and OrcaController).
extern const char* const kOrcaPython;
/// Python: the barrier certificates' QP as hybridnav solves it (controller/barrier_certificate.cpp).
extern const char* const kBarrierQpPython;
/// Python: barrier_certificate, pipeline: hybridnav (BarrierCertificateController::step).
extern const char* const kBarrierHybridnavPython;
/// Python: barrier_certificate, robotarium pipelines (step_robotarium).
extern const char* const kBarrierWalledPython;

}  // namespace hybridnav::engine::export_python
