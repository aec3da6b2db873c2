// argv_echo FILE ARG...: writes each ARG followed by a NUL byte to FILE, exits 0 (3 when FILE
// cannot be written). run_program_test reads FILE back to see the argv the child received.
#include <cstdio>

int main(int argc, char** argv) {
  if (argc < 2) {
    return 3;
  }
  std::FILE* f = std::fopen(argv[1], "wb");
  if (f == nullptr) {
    return 3;
  }
  for (int i = 2; i < argc; ++i) {
    std::fputs(argv[i], f);
    std::fputc('\0', f);
  }
  return std::fclose(f) == 0 ? 0 : 3;
}
