// osteomesh-tetgen IN OUT [PARENT_PID]: TetGen in a child process of the CLI or the workstation
// (see volmesh/TetGenMesher.h). A program of its own, linked with TetGen and little else, so that
// it starts in a few milliseconds: the CLI, with ITK and VTK, takes about 70 ms to start, as long
// as TetGen takes on a small bone.
#include <cerrno>
#include <cstdio>
#include <cstdlib>

#include "volmesh/TetGenMesher.h"

int main(int argc, char** argv) {
  if (argc != 3 && argc != 4) {
    std::fprintf(stderr, "usage: osteomesh-tetgen IN OUT [PARENT_PID] (run by osteomesh and osteomesh-cli)\n");
    return 2;
  }
  long parent = 0;
  if (argc == 4) {
    char* end = nullptr;
    errno = 0;
    parent = std::strtol(argv[3], &end, 10);
    if (errno != 0 || end == argv[3] || *end != '\0' || parent < 1) {
      std::fprintf(stderr, "osteomesh-tetgen: PARENT_PID must be a process id, not '%s'\n", argv[3]);
      return 2;
    }
  }
  return osteo::volmesh::tetgenWorkerMain(argv[1], argv[2], parent);
}
