// The decoder's sorting and selection: an introsort, as std::sort is, and a quickselect on the same
// partition, as std::nth_element is, without the standard library's sorting networks and special
// cases, which in WebAssembly cost kilobytes of code for each type sorted. Every order decoding
// sorts or selects by (the faces of the boundary and of the base check, link vertices, vertex
// pairs, base tets, walk candidates) is total, so that equal elements are identical: any correct
// algorithm gives the same result, and these decode exactly what std::sort and std::nth_element
// did (tests/test_sort.cpp checks them against both).
#pragma once

#include <cstddef>
#include <utility>

namespace tetspray {

namespace sort_detail {

// Below this many elements, insertion sort: short ranges are what the decoder mostly sorts
// (a link's vertices, the faces around one vertex, a walk's candidates).
constexpr size_t kInsertionMax = 24;

struct Ascending {
  template <class T>
  bool operator()(const T& a, const T& b) const {
    return a < b;
  }
};

template <class T, class Less>
void insertionSort(T* a, size_t n, Less less) {
  for (size_t i = 1; i < n; ++i) {
    const T x = a[i];
    size_t j = i;
    for (; j > 0 && less(x, a[j - 1]); --j) a[j] = a[j - 1];
    a[j] = x;
  }
}

template <class T, class Less>
void siftDown(T* a, size_t i, size_t n, Less less) {
  const T x = a[i];
  for (size_t c; (c = 2 * i + 1) < n; i = c) {
    if (c + 1 < n && less(a[c], a[c + 1])) ++c;
    if (!less(x, a[c])) break;
    a[i] = a[c];
  }
  a[i] = x;
}

// The fallback when partitions keep coming out lopsided: O(n log n) whatever the input, so that
// a hostile stream cannot make a sort or a selection quadratic.
template <class T, class Less>
void heapSort(T* a, size_t n, Less less) {
  for (size_t i = n / 2; i-- > 0;) siftDown(a, i, n, less);
  for (size_t i = n; i-- > 1;) {
    std::swap(a[0], a[i]);
    siftDown(a, 0, i, less);
  }
}

// Hoare's partition of n >= 3 elements around the median of the first, middle and last: returns
// k, 0 < k < n, with no element of [0, k) after the pivot and none of [k, n) before it. (With the
// pivot at the middle, both parts are non-empty and the scans stay inside the range.)
template <class T, class Less>
size_t partition(T* a, size_t n, Less less) {
  const size_t m = n / 2;
  if (less(a[m], a[0])) std::swap(a[0], a[m]);
  if (less(a[n - 1], a[m])) {
    std::swap(a[m], a[n - 1]);
    if (less(a[m], a[0])) std::swap(a[0], a[m]);
  }
  const T pivot = a[m];
  size_t i = 0, j = n - 1;
  for (;;) {
    while (less(a[i], pivot)) ++i;
    while (less(pivot, a[j])) --j;
    if (i >= j) return j + 1;
    std::swap(a[i++], a[j--]);
  }
}

// 2 log2(n): the partitions std::sort allows before it turns to heapsort.
inline unsigned depthLimit(size_t n) {
  unsigned depth = 0;
  for (; n > 1; n >>= 1) depth += 2;
  return depth;
}

template <class T, class Less>
void introSort(T* a, size_t n, unsigned depth, Less less) {
  while (n > kInsertionMax) {
    if (depth-- == 0) {
      heapSort(a, n, less);
      return;
    }
    // The smaller part recursively, the larger in the loop: the recursion is at most log2(n) deep.
    const size_t k = partition(a, n, less);
    if (k < n - k) {
      introSort(a, k, depth, less);
      a += k;
      n -= k;
    } else {
      introSort(a + k, n - k, depth, less);
      n = k;
    }
  }
  insertionSort(a, n, less);
}

}  // namespace sort_detail

// Sorts [first, last) of contiguous elements by operator<, which must be a total order (see
// above). One instantiation per element type, whatever the iterator.
template <class It>
void sortAscending(It first, It last) {
  const size_t n = size_t(last - first);
  if (n > 1)
    sort_detail::introSort(&*first, n, sort_detail::depthLimit(n), sort_detail::Ascending());
}

// The element that sorting [first, last) of contiguous elements by `less`, a total order, would
// put at first + r (r < last - first); reorders the range.
template <class It, class Less>
auto nthElement(It first, It last, size_t r, Less less) -> decltype(*first) {
  auto* a = &*first;
  size_t n = size_t(last - first);
  for (unsigned depth = sort_detail::depthLimit(n); n > sort_detail::kInsertionMax;) {
    if (depth-- == 0) {
      sort_detail::heapSort(a, n, less);
      return a[r];
    }
    const size_t k = sort_detail::partition(a, n, less);
    if (r < k) {
      n = k;
    } else {
      a += k;
      n -= k;
      r -= k;
    }
  }
  sort_detail::insertionSort(a, n, less);
  return a[r];
}

}  // namespace tetspray
