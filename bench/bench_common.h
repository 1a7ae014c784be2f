/* What both benchmarks print about the machine, so that runs on different machines can be told apart:
 * the CPU model and the kernel path the runtime uses; and JSON string output. Header-only. */
#ifndef GA_BENCH_COMMON_H
#define GA_BENCH_COMMON_H

#include "gltfanim.h"

#include <stdio.h>
#include <string.h>

/* /proc/cpuinfo's first "model name" (Linux), else "unknown". */
static inline void bench_cpu_model(char* out, size_t size) {
    snprintf(out, size, "unknown");
    FILE* f = fopen("/proc/cpuinfo", "r");
    if (!f) return;
    char line[512];
    while (fgets(line, sizeof line, f)) {
        if (strncmp(line, "model name", 10) != 0) continue;
        const char* colon = strchr(line, ':');
        if (!colon) continue;
        colon++;
        while (*colon == ' ' || *colon == '\t') colon++;
        snprintf(out, size, "%s", colon);
        size_t n = strlen(out);
        while (n && (out[n - 1] == '\n' || out[n - 1] == '\r' || out[n - 1] == ' ')) out[--n] = 0;
        break;
    }
    fclose(f);
}

/* ga_kernel_path from its name ("auto", "scalar", "sse2", "avx2", "avx512"); -1 if unknown. */
static inline int bench_kernel_path(const char* name) {
    static const char* const names[] = {"auto", "scalar", "sse2", "avx2", "avx512"};
    for (int i = 0; i < 5; i++)
        if (strcmp(name, names[i]) == 0) return i;
    return -1;
}

/* The kernel path ga_rig_create picks for `kernel_path` (a one-node rig); "unsupported" if none. */
static inline const char* bench_kernel_path_name(unsigned kernel_path) {
    static const char json[] = "{\"asset\":{\"version\":\"2.0\"},\"nodes\":[{}]}";
    ga_document* doc = NULL;
    const char* name = "unsupported";
    if (ga_load_memory(NULL, json, sizeof json - 1, NULL, &doc) == GA_SUCCESS) {
        ga_runtime_options options;
        memset(&options, 0, sizeof options);
        options.kernel_path = kernel_path;
        ga_rig* rig = NULL;
        if (ga_rig_create(doc, &options, &rig) == GA_SUCCESS) name = ga_rig_kernel_path(rig); /* static storage */
        ga_rig_free(rig);
    }
    ga_document_free(doc);
    return name;
}

/* `text` as a JSON string (quotes, backslashes and control characters escaped). */
static inline void bench_json_string(FILE* f, const char* text) {
    fputc('"', f);
    for (const unsigned char* c = (const unsigned char*)text; *c; c++) {
        if (*c == '"' || *c == '\\') fprintf(f, "\\%c", *c);
        else if (*c < 0x20) fprintf(f, "\\u%04x", *c);
        else fputc(*c, f);
    }
    fputc('"', f);
}

/* The fields every JSON result starts with. */
static inline void bench_json_header(FILE* f, const char* bench, const char* kernel_path) {
    char cpu[256];
    bench_cpu_model(cpu, sizeof cpu);
    fprintf(f, "\"bench\":");
    bench_json_string(f, bench);
    fprintf(f, ",\"version\":");
    bench_json_string(f, ga_version());
    fprintf(f, ",\"cpu\":");
    bench_json_string(f, cpu);
    fprintf(f, ",\"kernel_path\":");
    bench_json_string(f, kernel_path);
}

#endif /* GA_BENCH_COMMON_H */
