// A deliberate data race (an unsynchronised sum in an OpenMP loop). The TSan
// stage of .ci/sanitize requires ThreadSanitizer to report it, so a TSan
// setup that has gone blind (Archer not loaded, flags lost) fails CI instead
// of passing silently.
#include <cstdio>

int main() {
    double sum = 0.0;
#pragma omp parallel for num_threads(2)
    for (int i = 0; i < 200000; ++i)
        sum += i;
    std::printf("%g\n", sum);
    return 0;
}
