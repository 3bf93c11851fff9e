#include <fmt/format.h>
int main() { fmt::print("bolus {}\n", BOLUS_VERSION); }
