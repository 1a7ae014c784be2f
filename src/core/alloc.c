/* Allocation: the caller's allocator with malloc/free defaults, and a bump arena for documents. */
#define _DEFAULT_SOURCE 1 /* madvise / MADV_HUGEPAGE */
#include "core/internal.h"

#include <stdlib.h>
#if defined(__linux__)
#    include <sys/mman.h>
#endif

/* Large blocks (JSON tokens, whole files, buffers) are asked to use transparent huge pages: on first
 * touch the kernel then maps 2 MiB at a time instead of faulting every 4 KiB page, which dominates
 * loading large files on virtual machines. Only a hint: nothing changes if THP is unavailable. */
static void ga__advise_huge_pages(void* p, size_t size) {
#if defined(__linux__) && defined(MADV_HUGEPAGE)
    const uintptr_t huge = (uintptr_t)2 << 20;
    if (size < 4 * huge) return;
    uintptr_t start = ((uintptr_t)p + huge - 1) & ~(huge - 1);
    uintptr_t end = ((uintptr_t)p + size) & ~(huge - 1);
    if (end > start) (void)madvise((void*)start, (size_t)(end - start), MADV_HUGEPAGE);
#else
    (void)p;
    (void)size;
#endif
}

static void* ga__default_alloc(void* user, size_t size) {
    (void)user;
    /* Poses and clips need 16-byte alignment; malloc gives only 8 on 32-bit targets such as wasm32. */
    void* p = NULL;
    if (_Alignof(max_align_t) >= 16) {
        p = malloc(size);
    } else if (size <= SIZE_MAX - 15u) {
        p = aligned_alloc(16, (size + 15u) & ~(size_t)15u);
    }
    if (p) ga__advise_huge_pages(p, size);
    return p;
}

static void ga__default_free(void* user, void* ptr) {
    (void)user;
    free(ptr);
}

ga_allocator ga__allocator_or_default(const ga_allocator* allocator) {
    ga_allocator result = {ga__default_alloc, ga__default_free, NULL};
    if (allocator && allocator->alloc && allocator->free) result = *allocator;
    return result;
}

void* ga__alloc(const ga_allocator* a, size_t size) {
    if (size == 0) size = 1;
    return a->alloc(a->user, size);
}

void* ga__alloc_array(const ga_allocator* a, size_t count, size_t size) {
    size_t bytes;
    if (__builtin_mul_overflow(count, size, &bytes)) return NULL;
    return ga__alloc(a, bytes);
}

void* ga__calloc_array(const ga_allocator* a, size_t count, size_t size) {
    size_t bytes;
    if (__builtin_mul_overflow(count, size, &bytes)) return NULL;
    void* p = ga__alloc(a, bytes);
    if (p) memset(p, 0, bytes);
    return p;
}

void ga__free(const ga_allocator* a, void* ptr) {
    if (ptr) a->free(a->user, ptr);
}

/* ---- arena ---------------------------------------------------------------------------------- */

struct ga_arena_block {
    ga_arena_block* next;
    size_t capacity;
    /* data follows, 16-byte aligned */
};

enum {
    GA_ARENA_HEADER = (sizeof(ga_arena_block) + 15) & ~(size_t)15,
    GA_ARENA_MIN_BLOCK = 64 * 1024,
    GA_ARENA_MAX_BLOCK = 256 * 1024, /* regular blocks stop growing here: at most this much is wasted */
    GA_ARENA_DEDICATED = 256 * 1024  /* requests this large (or over half a new block) get their own */
};

void ga__arena_init(ga_arena* arena, const ga_allocator* allocator) {
    memset(arena, 0, sizeof *arena);
    arena->allocator = ga__allocator_or_default(allocator);
}

static ga_arena_block* ga__arena_block(ga_arena* arena, size_t capacity) {
    size_t total;
    if (__builtin_add_overflow(capacity, (size_t)GA_ARENA_HEADER, &total)) return NULL;
    ga_arena_block* block = (ga_arena_block*)ga__alloc(&arena->allocator, total);
    if (!block) return NULL;
    block->capacity = capacity;
    arena->total_bytes += total;
    return block;
}

/* Regular blocks grow geometrically (64 KiB .. 256 KiB), so a document of n bytes costs O(log n + n / 256 KiB)
 * allocator calls and wastes at most one partly used block. */
static size_t ga__next_regular_capacity(const ga_arena* arena) {
    size_t capacity = arena->capacity ? arena->capacity * 2 : GA_ARENA_MIN_BLOCK;
    return capacity > GA_ARENA_MAX_BLOCK ? GA_ARENA_MAX_BLOCK : capacity;
}

static bool ga__arena_grow(ga_arena* arena, size_t capacity) {
    ga_arena_block* block = ga__arena_block(arena, capacity);
    if (!block) return false;
    block->next = arena->head;
    arena->head = block;
    arena->used = 0;
    arena->capacity = capacity;
    return true;
}

/* A large array gets an exactly sized block, linked behind the current one, so the current block
 * keeps serving small requests and no block is sized after a large one (which would waste as much again). */
static void* ga__arena_dedicated(ga_arena* arena, size_t size) {
    ga_arena_block* block = ga__arena_block(arena, size);
    if (!block) return NULL;
    if (arena->head) {
        block->next = arena->head->next;
        arena->head->next = block;
    } else {
        block->next = NULL;
        arena->head = block;
        arena->used = arena->capacity = size; /* full: the next small request opens a regular block */
    }
    return (uint8_t*)block + GA_ARENA_HEADER;
}

void* ga__arena_alloc(ga_arena* arena, size_t size) {
    if (size == 0) size = 1;
    size_t rounded;
    if (__builtin_add_overflow(size, (size_t)15, &rounded)) return NULL;
    rounded &= ~(size_t)15;
    uint8_t* p;
    if (arena->head && arena->capacity - arena->used >= rounded) {
        p = (uint8_t*)arena->head + GA_ARENA_HEADER + arena->used;
        arena->used += rounded;
    } else if (rounded >= GA_ARENA_DEDICATED || rounded > ga__next_regular_capacity(arena) / 2) {
        p = (uint8_t*)ga__arena_dedicated(arena, rounded);
        if (!p) return NULL;
    } else {
        if (!ga__arena_grow(arena, ga__next_regular_capacity(arena))) return NULL;
        p = (uint8_t*)arena->head + GA_ARENA_HEADER;
        arena->used = rounded;
    }
    memset(p, 0, size);
    return p;
}

void* ga__arena_array(ga_arena* arena, size_t count, size_t size) {
    size_t bytes;
    if (__builtin_mul_overflow(count, size, &bytes)) return NULL;
    return ga__arena_alloc(arena, bytes);
}

char* ga__arena_strndup(ga_arena* arena, const char* s, size_t n) {
    size_t bytes;
    if (__builtin_add_overflow(n, (size_t)1, &bytes)) return NULL;
    char* p = (char*)ga__arena_alloc(arena, bytes);
    if (!p) return NULL;
    if (n) memcpy(p, s, n);
    p[n] = 0;
    return p;
}

void ga__arena_free(ga_arena* arena) {
    ga_arena_block* block = arena->head;
    while (block) {
        ga_arena_block* next = block->next;
        ga__free(&arena->allocator, block);
        block = next;
    }
    arena->head = NULL;
    arena->used = arena->capacity = 0;
}
