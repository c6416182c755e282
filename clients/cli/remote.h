// cdr-cli's client mode: the same requests sent to a cdr-server over gRPC.
#ifndef CDR_CLIENTS_CLI_REMOTE_H_
#define CDR_CLIENTS_CLI_REMOTE_H_

#include <string>

#include "absl/status/statusor.h"
#include "absl/time/time.h"
#include "cdr/v1/cdr.pb.h"

namespace cdr::cli {

// Calls cdr.v1.ConflictResolution/Resolve (Detect) on `address` (HOST:PORT)
// with a deadline of `timeout`. The server's status is returned unchanged
// (gRPC codes are absl codes), its message prefixed "server HOST:PORT: ".
absl::StatusOr<v1::ResolveResponse> RemoteResolve(const std::string& address,
                                                  const v1::ResolveRequest& request,
                                                  absl::Duration timeout);
absl::StatusOr<v1::DetectResponse> RemoteDetect(const std::string& address,
                                                const v1::DetectRequest& request,
                                                absl::Duration timeout);

}  // namespace cdr::cli

#endif  // CDR_CLIENTS_CLI_REMOTE_H_
