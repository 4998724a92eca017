#pragma once
// Counts global operator new calls while switched on (a LimitMalloc-style
// check that hot loops do not touch the heap). The replacement operators live
// in alloc_counter.cpp, a separate translation unit.
namespace testing_alloc {
//! Clears the count.
void reset();
//! Starts or stops counting.
void counting(bool on);
//! Allocations counted.
long count();
}  // namespace testing_alloc
