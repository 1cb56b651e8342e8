// swarmdrive command line (placeholder until the plan command lands).
#include <cstdio>

int main() {
  std::puts("swarmdrive " SWARMDRIVE_VERSION);
  return 0;
}
