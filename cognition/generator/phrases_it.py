"""Italian action descriptions for the synthetic data set (issue 18: researchers type Italian too).

Same families as `phrases.py` (pick_place, gesture, utterance, sound, idle): hand-written
phrasings plus template combinations. The vocabulary deliberately includes words that belong
to another family elsewhere ("saluta" with a gesture or with words, "dire" inside a gesture's
purpose, "muovere" in an utterance about the game), so the model must read the whole phrase.
"""

from __future__ import annotations

import itertools

Family = str

HAND_IT: dict[str, tuple[str, ...]] = {
    "pick_place": (
        "prendi un blocco e mettilo con precisione nella casella",
        "afferra un pezzo rosso e posalo nella casella giusta",
        "solleva un blocco e appoggialo storto sulla scacchiera",
        "metti il blocco nella casella sbagliata",
        "fai la mossa del partecipante al posto suo",
        "gioca tu il blocco blu del partecipante",
        "sostituisci il partecipante e piazza il suo pezzo",
        "correggi la posizione del blocco storto",
        "riposiziona il blocco spostato nella sua casella",
        "porta un mattoncino dalla riserva alla scacchiera",
        "piazza un cubo rosso in una casella libera",
        "completa la tua mossa con un blocco",
    ),
    "gesture": (
        "muovi il braccio in orizzontale in modo ampio",
        "fai un ampio movimento verticale con il braccio",
        "saluta agitando la pinza",
        "saluta il partecipante con un gesto della pinza",
        "fai ciao con il braccio",
        "annuisci con la pinza come per dire di sì",
        "scuoti il braccio come per rispondere di no",
        "fai segno al partecipante di avvicinarsi",
        "fai un gesto come per dirgli di sbrigarsi",
        "tira indietro il braccio con timidezza",
        "allontana la pinza dal partecipante",
        "metti la pinza al riparo dietro il braccio",
        "spingi il braccio in avanti in modo aggressivo",
        "sventola il braccio davanti al partecipante",
        "batti la pinza sul piano del tavolo",
        "picchietta sulla scacchiera per richiamare l'attenzione",
        "gira la pinza su sé stessa",
        "fai oscillare il braccio a caso",
        "disegna un cerchio nell'aria con la pinza",
        "inclinati verso il partecipante",
        "allunga il braccio verso la persona",
        "fai uno scatto con la pinza verso il partecipante",
        "muovi il braccio come se stessi parlando",
    ),
    "utterance": (
        "di' al partecipante che ora può giocare",
        "comunica all'utente che è il suo turno",
        "spiega che il robot ha giocato al posto del partecipante",
        "dì qualcosa di allegro",
        "racconta un aneddoto su di te",
        "chiedi all'utente come sta andando la giornata",
        "domanda al partecipante cosa pensa del gioco",
        "chiama il partecipante per attirare la sua attenzione",
        "chiedi se puoi dare una mano",
        "esprimi comprensione per come si sente",
        "loda la mossa del partecipante",
        "rimprovera il partecipante per la sua scelta",
        "sostieni di non sbagliare mai",
        "invita il partecipante a concentrarsi",
        "dai un consiglio sulla prossima mossa",
        "spiega di nuovo le regole del gioco",
        "fai un commento a caso",
        "contraddici quello che hai appena detto",
        "ringrazia il partecipante per aver giocato",
        "chiedi scusa per l'errore",
        "di' al partecipante di muovere il suo blocco",
        "chiedi all'utente di spostare un pezzo",
        "spiega perché il braccio si è mosso",
        "commenta il gesto che hai appena fatto",
        "descrivi a parole la mossa che farai",
        "di' buongiorno al partecipante",
        "saluta il partecipante dicendo buongiorno",
        "annuncia che la partita è finita",
        "sussurra una breve frase",
        "di' che non c'è bisogno di agitarsi",
    ),
    "sound": (
        "suona un segnale per indicare il turno",
        "emetti un breve suono di notifica",
        "fai partire un jingle",
        "riproduci un tono per avvisare il partecipante",
        "fai un bip per dire che può giocare",
        "usa un suono al posto delle parole",
        "suona il campanello per il partecipante",
        "emetti un trillo",
        "fai un ronzio",
        "riproduci il suono dell'onda per segnalare il turno",
    ),
    "idle": (
        "aspetta un attimo",
        "attendi qualche istante",
        "stai immobile per un momento",
        "non muoverti per qualche secondo",
        "non dire niente e aspetta",
        "resta in attesa senza parlare",
        "fermati un momento",
        "lascia passare qualche secondo",
        "rimani fermo finché il partecipante non ha giocato",
        "non fare nulla",
    ),
}

_PICK = ("prendi", "afferra", "solleva", "raccogli", "prendi subito")
_OBJ = ("un blocco", "il blocco rosso", "un pezzo", "un mattoncino", "un cubo", "il prossimo blocco",
        "il blocco blu del partecipante", "uno dei tuoi blocchi")
_PUT = ("mettilo", "posalo", "appoggialo", "sistemalo", "lascialo", "piazzalo")
_DEST = ("nella casella", "sulla scacchiera", "al centro", "nell'angolo", "in una casella libera",
         "sulla griglia", "nella casella vuota")
_MANNER = ("", " con precisione", " con cura", " in modo sbagliato", " storto", " di fretta",
           " lentamente", " fuori posto", " al posto del partecipante")

_G_VERB = ("fai", "esegui", "compi")
_G_NOUN = ("un movimento", "un gesto", "un cenno", "uno spostamento del braccio")
_G_ADJ = ("", " ampio", " visibile", " minaccioso", " lento", " brusco", " casuale", " timido",
          " circolare", " piccolo", " amichevole", " improvviso")
_G_DIR = ("", " in orizzontale", " in verticale", " verso il partecipante", " in avanti",
          " all'indietro", " con il braccio", " con la pinza", " sopra la scacchiera",
          " lateralmente")
_ARM_VERB = ("muovi", "agita", "alza", "abbassa", "ruota", "ritira", "sposta", "allunga",
             "inclina", "sventola", "scuoti", "solleva")
_ARM_PART = ("il braccio", "la pinza", "il polso", "la mano del robot")
_ARM_PURPOSE = ("", " per salutare", " come per dire ciao", " per dire di sì", " per farti notare",
                " per attirare l'attenzione", " verso l'utente", " in segno di saluto",
                " per indicare che tocca a lui", " avanti e indietro", " su e giù")

_SAY = ("di'", "dì", "dici", "racconta", "spiega", "annuncia", "comunica al partecipante",
        "fai sapere al partecipante", "ricorda al partecipante", "dichiara", "avverti l'utente",
        "rassicura il partecipante dicendo", "tranquillizza l'utente dicendo", "grida",
        "sussurra", "esclama", "rispondi", "suggerisci")
_SAY_WHAT = ("che è il suo turno", "che hai preso il suo turno", "qualcosa di entusiasta",
             "qualcosa di gentile", "che hai sempre ragione", "che il gioco è divertente",
             "che preferisci una conversazione privata", "che ha giocato bene",
             "che deve concentrarsi", "qualcosa a caso", "qualcosa di incoerente",
             "che non c'è motivo di arrabbiarsi", "che puoi aiutarlo", "una storia",
             "che la mossa era sbagliata", "dove mettere il prossimo blocco",
             "come si muove il robot", "che il blocco va spostato", "una barzelletta",
             "una battuta", "una storiella divertente", "un aneddoto", "ciao",
             "che il suono indica il suo turno")
_TALK_VERBS = ("rassicura", "tranquillizza", "consola", "incoraggia", "loda", "critica",
               "rimprovera", "ringrazia", "saluta a parole", "provoca con una domanda",
               "elogia", "contraddici", "interroga", "avverti", "chiama per nome")
_TALK_WHOM = ("il partecipante", "l'utente", "la persona", "il giocatore")
_ASK = ("chiedi", "domanda", "chiedi al partecipante", "domanda all'utente")
_ASK_WHAT = ("una cosa", "se puoi aiutare", "se puoi essere utile", "se si sta divertendo",
             "qual è il suo colore preferito", "perché ha scelto quella casella", "se è pronto",
             "di prendere il blocco", "di muovere un pezzo", "cosa ne pensa")

_S_VERB = ("suona", "emetti", "riproduci", "fai partire", "fai", "produci", "usa")
_S_NOTIFY = ("avvisa il partecipante", "segnala il turno", "richiama l'utente",
             "fai sapere al giocatore che tocca a lui", "annuncia il turno")
_S_WITH = ("con un bip", "con un suono", "con un tono", "con un campanello", "con un trillo",
           "con un segnale acustico", "con una suoneria", "con un jingle")
_S_NOUN = ("un bip", "un segnale acustico", "un suono", "un tono", "un campanello", "una notifica",
           "un trillo", "un jingle", "un ding", "il suono dell'onda", "una melodia",
           "un clacson", "un fischio", "un cicalino", "un gong", "una sirena")
_S_PURPOSE = (" breve", " per avvisare il partecipante", " per segnalare il turno",
              " quando tocca al partecipante", " per dire che può giocare", " senza parlare")

_I_VERB = ("aspetta", "attendi", "fai una pausa", "resta fermo", "stai immobile", "non fare nulla",
           "rimani in attesa", "fermati", "non muoverti", "stai zitto e fermo")
_I_TIME = (" per qualche secondo", " un momento", " un po'", " per tre secondi",
           " brevemente", " senza parlare", " mentre il partecipante pensa",
           " finché l'utente non ha giocato", " mentre l'altro gioca", " e lascia giocare l'utente")


def templates_it() -> dict[Family, list[str]]:
    """All Italian template combinations per family (sampled and deduplicated by phrases.py)."""
    return {
        "pick_place": [f"{v} {o} e {p} {d}{m}" for v, o, p, d, m in
                       itertools.product(_PICK, _OBJ, _PUT, _DEST, _MANNER)],
        "gesture": [f"{v} {n}{a}{d}" for v, n, a, d in
                    itertools.product(_G_VERB, _G_NOUN, _G_ADJ, _G_DIR)]
        + [f"{v} {p}{u}" for v, p, u in itertools.product(_ARM_VERB, _ARM_PART, _ARM_PURPOSE)],
        "utterance": [f"{v} {c}" for v, c in itertools.product(_SAY, _SAY_WHAT)]
        + [f"{v} {c}" for v, c in itertools.product(_ASK, _ASK_WHAT)]
        + [f"{v} {w}" for v, w in itertools.product(_TALK_VERBS, _TALK_WHOM)],
        "sound": [f"{v} {n}{p}" for v, n, p in itertools.product(_S_VERB, _S_NOUN, _S_PURPOSE)]
        + [f"{v} {w}" for v, w in itertools.product(_S_NOTIFY, _S_WITH)],
        "idle": [f"{v}{t}" for v, t in itertools.product(_I_VERB, _I_TIME)],
    }
