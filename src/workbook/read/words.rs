//! Labels compared by their words, for workbooks whose labels are not spelled as the manual or
//! an alternative spells them: "Engine Nozzle Exit Area, ft^2" holds the words of "Nozzle Exit
//! Area", "Reference Area (Sref)" those of "Sref". A match is scored by the share of the cell's
//! words the label covers, so a label is found inside a longer one but not inside a sentence, and
//! a cell whose left-over words name a unit skyaero does not read ("Thrust (N)") never matches.

use crate::label::squash;
use crate::layout::Normalise;

/// A text's words: as written (for the unit check) and as their synonym groups name them.
#[derive(Debug, Clone)]
pub(super) struct Words {
    raw: Vec<String>,
    canon: Vec<String>,
}

impl Words {
    pub(super) fn of(n: &Normalise, text: &str) -> Words {
        let raw = n.words(text);
        let canon = raw.iter().map(|w| n.canonical(w).to_string()).collect();
        Words { raw, canon }
    }

    fn len(&self) -> usize {
        self.canon.len()
    }
}

/// How well a label matches a cell: the share of the cell's words the label covers, then how
/// many words that is. Higher is better.
#[derive(Debug, Clone, Copy, PartialEq, PartialOrd)]
pub(super) struct Score {
    share: f64,
    covered: usize,
}

/// The score of `label` on `cell`: every word of the label is a word of the cell (or a run of
/// them written together, "S ref" = "Sref"), or the whole label written together is such a run
/// ("A_e" = "Ae"); at least half the cell's words are covered; no word left over is a unit
/// skyaero does not read.
pub(super) fn score(n: &Normalise, label: &Words, cell: &Words) -> Option<Score> {
    if label.len() == 0 || cell.len() == 0 {
        return None;
    }
    let covered = cover_each(label, cell).or_else(|| cover_joined(label, cell))?;
    let count = covered.iter().filter(|c| **c).count();
    if count == 0 || count * 2 < cell.len() {
        return None;
    }
    let foreign = covered
        .iter()
        .zip(&cell.raw)
        .any(|(c, w)| !c && n.is_foreign_unit(w));
    if foreign {
        return None;
    }
    Some(Score {
        share: count as f64 / cell.len() as f64,
        covered: count,
    })
}

/// The cell words covered when each label word is a cell word or a run of them written together.
fn cover_each(label: &Words, cell: &Words) -> Option<Vec<bool>> {
    let mut covered = vec![false; cell.len()];
    for w in &label.canon {
        if let Some(i) = cell.canon.iter().position(|c| c == w) {
            covered[i] = true;
        } else {
            let (i, j) = run_spelling(&cell.canon, w)?;
            covered[i..j].iter_mut().for_each(|c| *c = true);
        }
    }
    Some(covered)
}

/// The cell words covered when the label written together is a run of cell words.
fn cover_joined(label: &Words, cell: &Words) -> Option<Vec<bool>> {
    let joined: String = label.canon.concat();
    let (i, j) = run_spelling(&cell.canon, &joined)
        .or_else(|| run_spelling(&cell.raw, &label.raw.concat()))?;
    let mut covered = vec![false; cell.len()];
    covered[i..j].iter_mut().for_each(|c| *c = true);
    Some(covered)
}

/// The run `words[i..j]` whose concatenation is `target`.
fn run_spelling(words: &[String], target: &str) -> Option<(usize, usize)> {
    for i in 0..words.len() {
        let mut s = String::new();
        for (j, w) in words.iter().enumerate().skip(i) {
            s.push_str(w);
            if s == target {
                return Some((i, j + 1));
            }
            if s.len() >= target.len() || !target.starts_with(&s) {
                break;
            }
        }
    }
    None
}

/// How close a cell's text is to a label, for "did you mean": the words the two share (a word
/// counts when one contains the other, three letters or more) over the words of both, or 0.5
/// when one text written together contains the other (four letters or more).
pub(super) fn likeness(label: &Words, label_text: &str, cell: &Words, cell_text: &str) -> f64 {
    let hits = label
        .canon
        .iter()
        .filter(|w| {
            cell.canon.iter().any(|c| {
                c == *w || (w.len() >= 3 && c.len() >= 3 && (c.contains(*w) || w.contains(c)))
            })
        })
        .count();
    let by_words = 2.0 * hits as f64 / (label.len() + cell.len()).max(1) as f64;
    let (a, b) = (squash(label_text), squash(cell_text));
    let by_letters = if a.len() >= 4 && b.len() >= 4 && (a.contains(&b) || b.contains(&a)) {
        0.5
    } else {
        0.0
    };
    by_words.max(by_letters)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::layout::layout;

    fn s(label: &str, cell: &str) -> Option<Score> {
        let n = &layout().normalise;
        score(n, &Words::of(n, label), &Words::of(n, cell))
    }

    #[test]
    fn a_label_is_found_inside_a_longer_one() {
        assert!(s("Exit Area", "Engine Nozzle Exit Area, ft^2").is_some());
        assert!(
            s("Nozzle Exit Area", "Engine Nozzle Exit Area")
                > s("Exit Area", "Engine Nozzle Exit Area")
        );
        assert!(s("Reference Area", "Reference Area (Sref), ft^2").is_some());
        assert!(s("Sref", "Sref (on), ft^2").is_some());
    }

    #[test]
    fn symbols_units_and_compass_words_compare_by_their_spelling() {
        assert!(s("S_ref", "Sref, ft^2").is_some());
        assert!(s("Sref", "S ref").is_some());
        assert!(s("A_e", "Ae (nozzle)").is_some());
        assert!(s("N-S", "North-South Wind").is_some());
        assert!(s("Vacuum Thrust, lbs", "Vacuum Thrust Ibs").is_some());
        assert!(s("Propellant Weight", "Propellant Wt, lbf").is_some());
    }

    #[test]
    fn a_word_in_a_sentence_or_beside_a_foreign_unit_is_no_match() {
        assert!(s("Motor", "Motor data here: thrust vs time from ignition").is_none());
        assert!(s("Thrust", "Thrust (N)").is_none());
        assert!(s("Thrust", "Thrust, kgf").is_none());
        assert!(s("Launch Site Temperature", "Launch Site Temperature, deg C").is_none());
        assert!(s("Exit Area", "Nozzle Throat Area").is_none());
    }
}
