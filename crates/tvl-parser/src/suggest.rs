//! "Did you mean": the one edit distance behind every suggestion — of names
//! (parameters, components, kinds, tracks, keywords) and of units — so that a
//! typo is measured the same way wherever it is made.
//!
//! The distance is the optimal-string-alignment form of Damerau–Levenshtein
//! (Damerau 1964; Levenshtein 1966): insertions, deletions, substitutions and
//! a swap of two neighbouring characters each cost one edit, over Unicode
//! characters (`µm` and `um` are one edit apart). A swap is the commonest
//! typing slip (`dmap` for `damp`, `mPA` … `Pma` for `MPa`), and plain
//! Levenshtein charges it two.

/// The edit distance between `a` and `b` in Unicode characters: insertions,
/// deletions, substitutions and transpositions of two neighbours count one
/// each (optimal string alignment: no substring is edited twice). Case
/// matters; callers that ignore it lower-case both sides.
pub fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    let m = b.len();
    // Three rows: i − 2, i − 1 and i.
    let mut before: Vec<usize> = vec![0; m + 1];
    let mut prev: Vec<usize> = (0..=m).collect();
    let mut cur: Vec<usize> = vec![0; m + 1];
    for i in 1..=a.len() {
        cur[0] = i;
        for j in 1..=m {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            let mut v = (prev[j] + 1).min(cur[j - 1] + 1).min(prev[j - 1] + cost);
            if i > 1 && j > 1 && a[i - 1] == b[j - 2] && a[i - 2] == b[j - 1] {
                v = v.min(before[j - 2] + 1);
            }
            cur[j] = v;
        }
        std::mem::swap(&mut before, &mut prev);
        std::mem::swap(&mut prev, &mut cur);
    }
    prev[m]
}

/// The closest candidate by edit distance, if it is close enough to be a
/// plausible typo (case differences count as half an edit): within half the
/// longer word's length, at least one and at most three edits. A candidate
/// equal to `word` is skipped (it is not a suggestion); of equally close
/// candidates the first wins.
pub fn closest<'a, I>(word: &str, candidates: I) -> Option<&'a str>
where
    I: IntoIterator<Item = &'a str>,
{
    let mut best: Option<(usize, &str)> = None;
    for c in candidates {
        if c == word {
            continue;
        }
        let d =
            if c.eq_ignore_ascii_case(word) { 0 } else { edit_distance(&word.to_lowercase(), &c.to_lowercase()) * 2 };
        let limit = word.chars().count().max(c.chars().count()).div_ceil(2);
        let limit = limit.clamp(1, 3) * 2;
        if d <= limit && best.is_none_or(|(bd, _)| d < bd) {
            best = Some((d, c));
        }
    }
    best.map(|(_, c)| c)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn edit_distance_counts_each_edit_once() {
        assert_eq!(edit_distance("", ""), 0);
        assert_eq!(edit_distance("", "ab"), 2);
        assert_eq!(edit_distance("ab", ""), 2);
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(edit_distance("µm", "um"), 1);
        assert_eq!(edit_distance("MPa", "MPa"), 0);
        // A swap of neighbours is one edit, not two.
        assert_eq!(edit_distance("dmap", "damp"), 1);
        assert_eq!(edit_distance("kgm", "kmg"), 1);
        assert_eq!(edit_distance("ab", "ba"), 1);
        // Optimal string alignment: `ca` → `abc` is three, not two.
        assert_eq!(edit_distance("ca", "abc"), 3);
        // Case matters here; `closest` folds it.
        assert_eq!(edit_distance("mpa", "MPa"), 2);
    }

    #[test]
    fn edit_distance_is_symmetric() {
        let words = ["", "a", "ab", "ba", "damp", "dmap", "thickness", "thicknes", "µm", "um", "kN/m", "kn/m"];
        for a in words {
            for b in words {
                assert_eq!(edit_distance(a, b), edit_distance(b, a), "{a:?} {b:?}");
            }
        }
    }

    #[test]
    fn closest_finds_typos() {
        let params = ["thickness", "rho", "E", "cp", "damp", "loss", "sublayers"];
        assert_eq!(closest("thicknes", params), Some("thickness"));
        assert_eq!(closest("dmap", params), Some("damp"));
        assert_eq!(closest("e", params), Some("E"));
        assert_eq!(closest("zzzzzz", params), None);
        assert_eq!(closest("damp", params), None, "the word itself is no suggestion");
    }
}
