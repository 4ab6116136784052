//! The cause chain of an error as text: the message of the error and of each of its sources
//! ([`std::error::Error::source`]), a source whose text a message already shown holds left
//! out. [`cause_chain`] is what the command line prints (one `caused by:` line per source),
//! [`cause_line`] the one-line form of an owed value's reason. Computes nothing of the paper;
//! it sits at the bottom of the layers so that every layer can describe an error it was handed.

use std::error::Error;

/// The messages of `error` and of each source in its chain, a source whose text one of the
/// messages kept before already holds left out (a message that quotes its whole chain, as
/// `cause_line` writes it, hides every source below it, not only the first).
fn chain_messages(error: &(dyn Error + 'static)) -> Vec<String> {
    let mut messages = vec![error.to_string()];
    let mut cause = error.source();
    while let Some(e) = cause {
        let text = e.to_string();
        if !messages.iter().any(|shown| shown.contains(&text)) {
            messages.push(text);
        }
        cause = e.source();
    }
    messages
}

/// The message of `error` followed by one `  caused by: …` line per source in its chain (a
/// source whose text a line above already shows is not repeated): what the CLI prints.
pub fn cause_chain(error: &(dyn Error + 'static)) -> String {
    chain_messages(error).join("\n  caused by: ")
}

/// The cause chain of `error` on one line (`a: b: c`), for the reason of an owed value.
pub fn cause_line(error: &(dyn Error + 'static)) -> String {
    chain_messages(error).join(": ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, thiserror::Error)]
    #[error("outer")]
    struct Outer(#[source] std::io::Error);

    #[test]
    fn the_chain_lists_each_source_once() {
        let error = Outer(std::io::Error::other("inner"));
        assert_eq!(cause_chain(&error), "outer\n  caused by: inner");
        assert_eq!(cause_line(&error), "outer: inner");
    }

    /// A message that quotes its source's whole chain, as the template errors do.
    #[derive(Debug, thiserror::Error)]
    #[error("template page.html: {}", cause_line(.0))]
    struct Quoting(#[source] Outer);

    #[test]
    fn a_message_holding_its_sources_text_prints_each_text_once() {
        let error = Quoting(Outer(std::io::Error::other("inner")));
        assert_eq!(cause_chain(&error), "template page.html: outer: inner");
        assert_eq!(cause_line(&error), "template page.html: outer: inner");
        // A source whose text is the message itself is not repeated.
        let chain = cause_chain(&Outer(std::io::Error::other("outer")));
        assert_eq!(chain, "outer");
    }
}
