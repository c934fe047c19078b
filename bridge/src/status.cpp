#include "spacs/bridge/status.hpp"

namespace spacs::bridge {

std::string_view status_name(Status status) {
  switch (status) {
    case Status::kOk: return "FSUIPC_ERR_OK";
    case Status::kOpen: return "FSUIPC_ERR_OPEN";
    case Status::kNoFs: return "FSUIPC_ERR_NOFS";
    case Status::kRegMsg: return "FSUIPC_ERR_REGMSG";
    case Status::kAtom: return "FSUIPC_ERR_ATOM";
    case Status::kMap: return "FSUIPC_ERR_MAP";
    case Status::kView: return "FSUIPC_ERR_VIEW";
    case Status::kVersion: return "FSUIPC_ERR_VERSION";
    case Status::kWrongFs: return "FSUIPC_ERR_WRONGFS";
    case Status::kNotOpen: return "FSUIPC_ERR_NOTOPEN";
    case Status::kNoData: return "FSUIPC_ERR_NODATA";
    case Status::kTimeout: return "FSUIPC_ERR_TIMEOUT";
    case Status::kSendMsg: return "FSUIPC_ERR_SENDMSG";
    case Status::kData: return "FSUIPC_ERR_DATA";
    case Status::kRunning: return "FSUIPC_ERR_RUNNING";
    case Status::kSize: return "FSUIPC_ERR_SIZE";
  }
  return "FSUIPC_ERR_?";
}

std::string_view status_message(Status status) {
  switch (status) {
    case Status::kOk: return "ok";
    case Status::kOpen: return "Attempt to Open when already Open";
    case Status::kNoFs: return "Cannot link to FSUIPC or WideClient";
    case Status::kRegMsg: return "Failed to Register common message with Windows";
    case Status::kAtom: return "Failed to create Atom for mapping filename";
    case Status::kMap: return "Failed to create a file mapping object";
    case Status::kView: return "Failed to open a view to the file map";
    case Status::kVersion: return "Incorrect version of FSUIPC, or not FSUIPC";
    case Status::kWrongFs: return "Sim is not version requested";
    case Status::kNotOpen: return "Call cannot execute, link not Open";
    case Status::kNoData: return "Call cannot execute: no requests accumulated";
    case Status::kTimeout: return "IPC timed out all retries";
    case Status::kSendMsg: return "IPC sendmessage failed all retries";
    case Status::kData: return "IPC request contains bad data";
    case Status::kRunning: return "Maybe running on WideClient, but FS not running on Server, or wrong FSUIPC";
    case Status::kSize: return "Read or Write request cannot be added, memory for Process is full";
  }
  return "unknown FSUIPC error";
}

}  // namespace spacs::bridge
