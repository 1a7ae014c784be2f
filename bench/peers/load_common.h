/* Shared by the side-by-side loading harnesses (load_gltfanim.c, load_cgltf.c, load_fastgltf.cpp):
 * thread CPU time and the output format. Each harness loads FILE once as a warm-up, then RUNS times,
 * and prints one line "NAME FILE ms ms ms ..." (thread CPU ms per timed load). One load happens in
 * peer_load_once, so that callgrind --toggle-collect=peer_load_once counts exactly one load. */
#ifndef GA_BENCH_PEERS_LOAD_COMMON_H
#define GA_BENCH_PEERS_LOAD_COMMON_H

#include <stdio.h>
#include <stdlib.h>
#include <time.h>

static double peer_cpu_ms(void) {
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return (double)ts.tv_sec * 1e3 + (double)ts.tv_nsec * 1e-6;
}

/* argv: FILE [RUNS] [VALIDATE: 1 (default) or 0]. Returns 0 on success. */
static int peer_main(const char* name, int argc, char** argv, int (*load_once)(const char* path, int validate)) {
    if (argc < 2) {
        fprintf(stderr, "usage: %s FILE [RUNS] [VALIDATE]\n", argv[0]);
        return 2;
    }
    int runs = argc > 2 ? atoi(argv[2]) : 9;
    int validate = argc > 3 ? atoi(argv[3]) : 1;
    printf("%s%s %s", name, validate ? "" : "-novalid", argv[1]);
    for (int i = -1; i < runs; i++) { /* i = -1: warm-up, not printed */
        double start = peer_cpu_ms();
        if (load_once(argv[1], validate) != 0) {
            fprintf(stderr, "%s: loading %s failed\n", name, argv[1]);
            return 1;
        }
        double elapsed = peer_cpu_ms() - start;
        if (i >= 0) printf(" %.3f", elapsed);
    }
    printf("\n");
    return 0;
}

#endif
